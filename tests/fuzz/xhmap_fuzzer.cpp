// Bytes of an rt/obstacles/xhmap sample: deserialization, then what
// xhmap-grid-viewer makes of it for its snapshot (FromXHMapMessage,
// RenderXhMap).
#include <cstddef>
#include <cstdint>

#include "XHMapPubSubTypes.h"
#include "clients/grid_viewer/snapshots.h"
#include "services/common/dds/checked_type.h"
#include "services/common/grid_messages/grid_messages.h"
#include "services/common/pictures/pictures.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// RenderXhMap calls cv::applyColorMap once per cell and once per pixel row
// of its colour bar (18 per bin), about 0.1 ms each here: rendering every
// map would hold the target near 100 inputs/s. Small maps are rendered, and
// of those one input in kRenderEvery, picked by a hash of its bytes so that
// a saved input replays the same way.
constexpr int kMaxRenderedCells = 16;
constexpr int kMaxRenderedBins = 3;
constexpr std::uint32_t kRenderEvery = 16;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap_msgs::msg::dds_::XHMap_ msg;
  if (xhmap::dds::DeserializeBytes<xhmap_msgs::msg::dds_::XHMap_PubSubType>(
          data, size, msg, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  xhmap::grid::XhMap map;
  if (!xhmap::grid::FromXHMapMessage(msg, map)) return 0;
  XHMAP_FUZZ_CHECK(map.layout.bands() == static_cast<int>(msg.bands()));
  XHMAP_FUZZ_CHECK(map.counts.size() == static_cast<std::size_t>(map.layout.cells()));
  if (map.layout.cells() > kMaxRenderedCells || map.layout.bins() > kMaxRenderedBins ||
      !xhmap::fuzz::OneIn(kRenderEvery, data, size)) {
    return 0;
  }
  const cv::Mat picture = xhmap::pictures::RenderXhMap(map);
  XHMAP_FUZZ_CHECK(!picture.empty());
  return 0;
}
