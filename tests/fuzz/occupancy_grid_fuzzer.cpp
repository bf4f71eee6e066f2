// Bytes of an rt/obstacles/grid sample: deserialization, then what the
// clients show of it: the terminal picture of xhmap-grid-viewer (the size
// check and GridView of its Show(), then DrawGrid), its PNG snapshot
// (FromOccupancyGridMessage, RenderOccupancyGrid) and the Python listener's view
// (Flatten), read the way Python reads it.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "OccupancyGridPubSubTypes.h"
#include "clients/grid_viewer/grid_text.h"
#include "clients/grid_viewer/snapshots.h"
#include "clients/python/native/listener_conversions.h"
#include "services/common/dds/checked_type.h"
#include "services/common/grid_messages/grid_messages.h"
#include "services/common/pictures/pictures.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using Message = nav_msgs::msg::dds_::OccupancyGrid_;

// Largest grid rendered to a picture [cells]. RenderOccupancyGrid draws
// 6 x 6 pixels per cell; bigger grids only cost time and memory here. Of
// the grids that fit, one input in kRenderEvery is drawn: drawing every one
// held the target near 250 inputs/s.
constexpr std::size_t kMaxRenderedCells = 1u << 12;
constexpr std::uint32_t kRenderEvery = 16;

void TerminalPicture(const Message& g) {
  // As grid_viewer_main.cpp Show() builds its view.
  xhmap::clients::GridView view;
  if (!xhmap::clients::ViewOfMessage(g, &view)) return;
  const std::vector<std::string> lines = xhmap::clients::DrawGrid(view, 78, 40);
  XHMAP_FUZZ_CHECK(lines.size() <= 40);
  for (const std::string& line : lines) XHMAP_FUZZ_CHECK(line.size() <= 78);
}

void Snapshot(const Message& g, bool render) {
  xhmap::grid::OccupancyGrid grid;
  if (!xhmap::grid::FromOccupancyGridMessage(g, grid)) return;
  XHMAP_FUZZ_CHECK(grid.width > 0 && grid.height > 0);
  XHMAP_FUZZ_CHECK(grid.data.size() == static_cast<std::size_t>(grid.width) * grid.height);
  if (!render || grid.data.size() > kMaxRenderedCells) return;
  const cv::Mat picture = xhmap::pictures::RenderOccupancyGrid(grid, {}, 6, {});
  XHMAP_FUZZ_CHECK(!picture.empty());
}

void PythonView(xhmap::listener::GridSample& sample) {
  xhmap::listener::Flatten(sample);
  const xhmap_listener_grid& v = sample.view;
  XHMAP_FUZZ_CHECK(v.data_size == sample.message.data().size());
  XHMAP_FUZZ_CHECK(v.width == sample.message.info().width());
  std::int64_t sum = std::strlen(v.header.frame_id);
  for (std::uint32_t i = 0; i < v.data_size; ++i) sum += v.data[i];
  xhmap::fuzz::Keep(sum);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap::listener::GridSample sample;
  if (xhmap::dds::DeserializeBytes<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(
          data, size, sample.message, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  TerminalPicture(sample.message);
  Snapshot(sample.message, xhmap::fuzz::OneIn(kRenderEvery, data, size));
  PythonView(sample);
  return 0;
}
