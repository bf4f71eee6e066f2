// Bytes of an rt/obstacles/xhmap sample: deserialization, then what
// xhmap-grid-viewer makes of it for its snapshot (FromXHMapMessage,
// RenderXhMap).
#include <cstddef>
#include <cstdint>

#include "XHMapPubSubTypes.h"
#include "clients/grid_viewer/snapshots.h"
#include "services/common/dds/checked_type.h"
#include "services/obstacle/xh/pictures.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// Largest map rendered [cells]; RenderXhMap draws 18 x 18 pixels per cell
// with one cv::applyColorMap call each (about 0.1 ms here), so bigger maps
// only slow the target down.
constexpr int kMaxRenderedCells = 16;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap_msgs::msg::dds_::XHMap_ msg;
  if (xhmap::dds::DeserializeBytes<xhmap_msgs::msg::dds_::XHMap_PubSubType>(
          data, size, msg, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  xhmap::xh::XhMap map;
  if (!xhmap::clients::FromXHMapMessage(msg, map)) return 0;
  XHMAP_FUZZ_CHECK(map.layout.bands() == static_cast<int>(msg.bands()));
  XHMAP_FUZZ_CHECK(map.counts.size() == static_cast<std::size_t>(map.layout.cells()));
  if (map.layout.cells() > kMaxRenderedCells) return 0;
  const cv::Mat picture = xhmap::xh::RenderXhMap(map);
  XHMAP_FUZZ_CHECK(!picture.empty());
  return 0;
}
