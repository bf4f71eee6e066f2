// Bytes of an rt/obstacles/tracks sample: deserialization, then what the
// clients show of it: xhmap-grid-viewer's track list (FromTracksMessage,
// FormatTrack) and the tracks drawn on its grid snapshot, and the Python
// listener's view (Flatten), read the way Python reads it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "ObstacleArrayPubSubTypes.h"
#include "clients/grid_viewer/grid_text.h"
#include "clients/grid_viewer/snapshots.h"
#include "clients/python/native/listener_conversions.h"
#include "services/common/dds/checked_type.h"
#include "services/common/pictures/pictures.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// The grid the tracks are drawn on: the demo's 6 m x 6 m at 0.1 m, all
// unknown.
const xhmap::grid::OccupancyGrid& DemoGrid() {
  static const xhmap::grid::OccupancyGrid grid = [] {
    xhmap::grid::OccupancyGrid g;
    g.resolution_m = 0.1;
    g.width = 60;
    g.height = 60;
    g.origin_x_m = 0.0;
    g.origin_y_m = -3.0;
    g.data.assign(static_cast<std::size_t>(g.width) * g.height, -1);
    return g;
  }();
  return grid;
}

// One input in kRenderEvery draws its tracks on the grid: drawing every
// one held the target near 250 inputs/s.
constexpr std::uint32_t kRenderEvery = 16;

void Viewer(const xhmap_msgs::msg::dds_::ObstacleArray_& msg, bool render) {
  std::vector<xhmap::pictures::TrackMark> marks;
  std::vector<xhmap::clients::TrackLine> lines;
  xhmap::clients::FromTracksMessage(msg, marks, lines);
  XHMAP_FUZZ_CHECK(marks.size() == lines.size());
  XHMAP_FUZZ_CHECK(marks.size() <= msg.obstacles().size());
  std::size_t text = 0;
  for (const auto& line : lines) text += xhmap::clients::FormatTrack(line).size();
  xhmap::fuzz::Keep(text);
  for (const auto& mark : marks) {
    XHMAP_FUZZ_CHECK(std::isfinite(mark.x_m) && std::isfinite(mark.y_m));
    XHMAP_FUZZ_CHECK(std::isfinite(mark.width_m) && mark.width_m >= 0.0);
  }
  if (!render) return;
  const cv::Mat picture = xhmap::pictures::RenderOccupancyGrid(DemoGrid(), {}, 6, marks);
  XHMAP_FUZZ_CHECK(!picture.empty());
}

void PythonView(xhmap::listener::TracksSample& sample) {
  xhmap::listener::Flatten(sample);
  const xhmap_listener_tracks& v = sample.view;
  XHMAP_FUZZ_CHECK(v.obstacle_count == sample.message.obstacles().size());
  double sum = static_cast<double>(std::strlen(v.header.frame_id));
  for (std::uint32_t i = 0; i < v.obstacle_count; ++i) {
    const xhmap_listener_obstacle& o = v.obstacles[i];
    sum += o.id + o.position_m[0] + o.velocity_covariance[8] + o.size_m[2] + o.age_s;
  }
  xhmap::fuzz::Keep(sum);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap::listener::TracksSample sample;
  if (xhmap::dds::DeserializeBytes<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType>(
          data, size, sample.message, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  Viewer(sample.message, xhmap::fuzz::OneIn(kRenderEvery, data, size));
  PythonView(sample);
  return 0;
}
