#ifndef XHMAP_OBSTACLE_TILT_HISTORY_H_
#define XHMAP_OBSTACLE_TILT_HISTORY_H_

#include <array>
#include <cstddef>

#include "services/obstacle/xh/xh_types.h"

namespace xhmap::obstacle {

// The last IMU tilt samples, to pair each disparity frame with the sample
// nearest in time not after it. Fixed capacity, no allocation.
class TiltHistory {
 public:
  static constexpr std::size_t kCapacity = 256;

  // Samples may arrive out of order; an older one than the newest kept is
  // still inserted in time order.
  void Add(double stamp_s, const geometry::RollPitch& tilt);

  // The newest sample with stamp <= time_s; false when there is none.
  bool At(double time_s, geometry::RollPitch& tilt, double& stamp_s) const;

  std::size_t size() const { return size_; }
  void Clear() { size_ = 0; }

 private:
  struct Entry {
    double stamp_s;
    geometry::RollPitch tilt;
  };
  // Sorted by stamp, oldest first, in a ring starting at begin_.
  std::array<Entry, kCapacity> ring_{};
  std::size_t begin_ = 0;
  std::size_t size_ = 0;

  const Entry& Get(std::size_t i) const { return ring_[(begin_ + i) % kCapacity]; }
  Entry& Get(std::size_t i) { return ring_[(begin_ + i) % kCapacity]; }
};

// The tilt one disparity frame is processed with.
struct TiltPairing {
  geometry::RollPitch tilt;  // the IMU's when live, else the fallback (the calibrated tilt)
  bool live = false;         // an IMU sample at most the timeout older than the frame
  double age_s = -1.0;       // [s] frame minus sample stamp; -1 when no sample is at or before it
};

// Pairs a frame stamped 'time_s' with the newest sample not after it; that
// sample is live when it is at most 'timeout_s' older. Otherwise 'fallback'.
TiltPairing PairTilt(const TiltHistory& history, double time_s, double timeout_s,
                     const geometry::RollPitch& fallback);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_TILT_HISTORY_H_
