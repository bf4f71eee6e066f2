#ifndef XHMAP_TESTS_DDS_HOSTILE_SAMPLES_H_
#define XHMAP_TESTS_DDS_HOSTILE_SAMPLES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "DisparityImagePubSubTypes.h"
#include "ImuPubSubTypes.h"

// Samples a hostile or broken peer could send, as the bytes on the wire:
// what the hostile publisher sends and what the reader tests feed in.
namespace xhmap::testing {

// What a hostile disparity sample is made of.
enum class HostileCase {
  kGood,              // a valid frame (for comparison)
  kBadBool2,          // valid_window.do_rectify byte = 2
  kBadBool3,          // ... = 3
  kBadBool255,        // ... = 255
  kTruncated,         // the first half of a valid sample
  kSequenceOverrun,   // image.data claims more bytes than the payload has
  kBadEncapsulation,  // an encapsulation id no reader knows
  kHuge,              // a valid 8192 x 8192 32FC1 frame (256 MiB)
  kFutureStamp,       // stamped 2147483647 s (year 2038)
  kNaN,               // NaN in every float field and every pixel
  kInf,               // +Inf in every float field and every pixel
  kEmptyImage,        // 0 x 0, no data
};

// Parses a case name as the hostile publisher takes it ("bad_bool", "bad_bool3",
// "bad_bool255", "truncated", "seq_overrun", "bad_encapsulation", "huge",
// "future", "nan", "inf", "empty", "good"); false if unknown.
bool ParseHostileCase(const std::string& name, HostileCase& out);
std::vector<std::string> HostileCaseNames();

// A valid 32FC1 disparity of 'width' x 'height': 20 px everywhere, f = 486
// px, B = 0.12 m, stamped 'stamp_s'.
stereo_msgs::msg::dds_::DisparityImage_ GoodDisparity(std::uint32_t width, std::uint32_t height,
                                                      double stamp_s);

// The serialized bytes of the case, from a 'width' x 'height' frame stamped
// 'stamp_s' (kHuge ignores the size).
std::vector<std::uint8_t> HostileDisparityBytes(HostileCase c, std::uint32_t width,
                                                std::uint32_t height, double stamp_s);

// An IMU sample stamped 'stamp_s' with orientation (w, 0, 0, 0) (level for
// w = 1), serialized.
std::vector<std::uint8_t> ImuBytes(double stamp_s, double w = 1.0);

}  // namespace xhmap::testing

#endif  // XHMAP_TESTS_DDS_HOSTILE_SAMPLES_H_
