// Watches a running obstacle service for the multi-process service tests:
// prints one line per grid, track list and diagnostics message, with the
// grid checked against expected occupied discs and free points.
//
//   xhmap_service_probe --domain N [--duration S] [--max-grids K]
//       [--occupied X,Y,R]... [--free X,Y]... [--margin M]
//       [--transport NAME] [--profiles FILE] [--cells] [--disparity]
// The participant is the services' one: the transport profile (default
// localhost) after the ROS 2 environment variables.
// Lines:
//   GRID n=K stamp=T occupied=A/B free=C/D size=WxH outside=E
//     (E: occupied cells, value >= 50, farther than 'margin' from every
//     expected disc: false obstacles, e.g. floor left in the grid)
//   TRACKS n=K id:x:y ...
//   DIAG name=NAME level=L tilt=... bad=N rate=R
//   CELLS stamp=T resolution=R unknown=A free=B occupied=C   (--cells, after
//     each GRID: cells < 0, == 0, >= 50)
//   DISPARITY stamp=T bytes=N size=WxH f=F t=T   (--disparity: each
//     rt/stereo/disparity sample; N its serialized size)
// Exit: 0 after the duration or K grids, 2 bad arguments, 4 DDS error.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "DiagnosticArrayPubSubTypes.h"
#include "DisparityImagePubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/raw_bytes_type.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/grid/cell_values.h"
#include "services/common/program/command_line.h"

namespace {

struct Disc {
  double x, y, r;
};

// Value of the cell holding base_link point (x, y), or -2 outside the grid.
int CellAt(const nav_msgs::msg::dds_::OccupancyGrid_& g, double x, double y) {
  const double res = g.info().resolution();
  // Compared as doubles: the origin and resolution received can be anything.
  const double colf = std::floor((x - g.info().origin().position().x()) / res);
  const double rowf = std::floor((y - g.info().origin().position().y()) / res);
  if (!(colf >= 0.0 && colf < g.info().width() && rowf >= 0.0 && rowf < g.info().height())) {
    return -2;
  }
  const auto col = static_cast<std::size_t>(colf), row = static_cast<std::size_t>(rowf);
  const std::size_t i = row * g.info().width() + col;
  return i < g.data().size() ? static_cast<int8_t>(g.data()[i]) : -2;
}

// Occupied cells (shown occupied: value >= 50) whose centre is farther than r + margin_m
// from the centre of every disc; -1 when the data does not match the size.
int OccupiedOutside(const nav_msgs::msg::dds_::OccupancyGrid_& g, const std::vector<Disc>& discs,
                    double margin_m) {
  const double res = g.info().resolution();
  const double x0 = g.info().origin().position().x(), y0 = g.info().origin().position().y();
  if (g.data().size() != static_cast<std::size_t>(g.info().width()) * g.info().height()) return -1;
  // A grid with no columns would still walk every claimed row (up to 2^32).
  if (g.data().empty()) return 0;
  int count = 0;
  for (std::uint32_t row = 0; row < g.info().height(); ++row) {
    for (std::uint32_t col = 0; col < g.info().width(); ++col) {
      const int v =
          static_cast<int8_t>(g.data()[static_cast<std::size_t>(row) * g.info().width() + col]);
      if (!xhmap::grid::IsShownOccupied(v)) continue;
      const double x = x0 + (col + 0.5) * res, y = y0 + (row + 0.5) * res;
      bool near = false;
      for (const auto& d : discs) {
        near = near || std::hypot(x - d.x, y - d.y) <= d.r + margin_m;
      }
      count += near ? 0 : 1;
    }
  }
  return count;
}

// True when a cell shown occupied overlaps disc d.
bool DiscOccupied(const nav_msgs::msg::dds_::OccupancyGrid_& g, const Disc& d) {
  const double res = g.info().resolution();
  const double x0 = g.info().origin().position().x(), y0 = g.info().origin().position().y();
  const std::uint64_t width = g.info().width(), height = g.info().height();
  // Only the cells the data holds are visited, so the walk is bounded by the
  // sample's size whatever size and resolution a received grid claims.
  if (!(res > 0.0) || g.data().size() != width * height || g.data().empty()) return false;
  // Cell index range of the disc's bounding box, clipped to the grid (as
  // doubles first: the origin and resolution can be anything).
  const auto range = [res](double low, double high, double origin, std::uint64_t cells) {
    const double first = std::max(0.0, std::floor((low - origin) / res));
    const double last =
        std::min(static_cast<double>(cells) - 1.0, std::floor((high - origin) / res));
    return std::make_pair(first, last);
  };
  const auto [col_first, col_last] = range(d.x - d.r, d.x + d.r, x0, width);
  const auto [row_first, row_last] = range(d.y - d.r, d.y + d.r, y0, height);
  if (!(col_first <= col_last && row_first <= row_last)) return false;
  const auto rows_end = static_cast<std::uint64_t>(row_last) + 1;
  const auto cols_end = static_cast<std::uint64_t>(col_last) + 1;
  for (auto row = static_cast<std::uint64_t>(row_first); row < rows_end; ++row) {
    for (auto col = static_cast<std::uint64_t>(col_first); col < cols_end; ++col) {
      if (!xhmap::grid::IsShownOccupied(static_cast<int8_t>(g.data()[row * width + col]))) continue;
      // The point of the cell nearest to the disc's centre.
      const double cx = std::clamp(d.x, x0 + col * res, x0 + (col + 1) * res);
      const double cy = std::clamp(d.y, y0 + row * res, y0 + (row + 1) * res);
      if (std::hypot(cx - d.x, cy - d.y) <= d.r) return true;
    }
  }
  return false;
}

// Cells < 0, == 0 and shown occupied.
void PrintCells(const nav_msgs::msg::dds_::OccupancyGrid_& g) {
  int unknown = 0, free_cells = 0, occupied = 0;
  for (const auto v : g.data()) {
    const int value = static_cast<int8_t>(v);
    unknown += value < 0;
    free_cells += value == 0;
    occupied += xhmap::grid::IsShownOccupied(value);
  }
  std::printf("CELLS stamp=%d.%09u resolution=%.4f unknown=%d free=%d occupied=%d\n",
              g.header().stamp().sec(), g.header().stamp().nanosec(), g.info().resolution(),
              unknown, free_cells, occupied);
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1, max_grids = 0;
  double duration_s = 30.0;
  double margin_m = 0.2;
  std::vector<std::string> occupied_text;
  std::vector<std::string> free_text;
  CLI::App app(
      "Watches rt/obstacles/grid, rt/obstacles/tracks and rt/diagnostics and prints one line\n"
      "per sample: READY, GRID (with the checks of --occupied and --free), TRACKS, DIAG.",
      "xhmap_service_probe");
  xhmap::program::AddDomainOption(app, &domain, "");
  app.add_option("--duration", duration_s, "seconds to watch")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--max-grids", max_grids, "exit after N grids (default 0: watch --duration)")
      ->check(xhmap::program::AtLeast(0));
  app.add_option("--margin", margin_m, "occupied cells this far [m] outside a disc still count")
      ->check(xhmap::program::NonNegative())
      ->capture_default_str();
  app.add_option("--occupied", occupied_text, "a disc X,Y,R [m] that must hold an occupied cell")
      ->type_name("X,Y,R")
      ->allow_extra_args(false)
      ->check(xhmap::program::FiniteList(3));
  app.add_option("--free", free_text, "a point X,Y [m] whose cell must not be occupied")
      ->type_name("X,Y")
      ->allow_extra_args(false)
      ->check(xhmap::program::FiniteList(2));
  bool cells = false, disparity = false;
  app.add_flag("--cells", cells, "print a CELLS line after each GRID");
  app.add_flag("--disparity", disparity, "print a DISPARITY line per rt/stereo/disparity sample");
  std::string transport = "localhost";
  std::string profiles;
  xhmap::program::AddTransportOption(app, &transport);
  xhmap::program::AddProfilesOption(app, &profiles);
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  std::vector<Disc> occupied;
  for (const std::string& text : occupied_text) {
    const std::vector<double> v = xhmap::program::SplitFiniteList(text);
    occupied.push_back({v[0], v[1], v[2]});
  }
  std::vector<Disc> free_points;
  for (const std::string& text : free_text) {
    const std::vector<double> v = xhmap::program::SplitFiniteList(text);
    free_points.push_back({v[0], v[1], 0.0});
  }
  xhmap::dds::StopSignal stop;
  try {
    xhmap::dds::Participant participant(xhmap::dds::RosParticipantOptions(
        xhmap::dds::ReadRosEnvironment(), domain, transport, profiles, "xhmap_service_probe",
        xhmap::dds::SecurityConfig{}));
    namespace dds = xhmap::dds;
    dds::Reader<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> grids(
        participant, "rt/obstacles/grid", "map", dds::SampleLimit(dds::kGridMaxSampleBytes));
    dds::Reader<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType> tracks(
        participant, "rt/obstacles/tracks", "default",
        dds::SampleLimit(dds::kTracksMaxSampleBytes));
    dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType> diagnostics(
        participant, "rt/diagnostics", "default",
        dds::SampleLimit(dds::kDiagnosticsMaxSampleBytes));
    using DisparityType = stereo_msgs::msg::dds_::DisparityImage_PubSubType;
    std::unique_ptr<dds::Reader<DisparityType>> disparities;
    if (disparity) {
      disparities = std::make_unique<dds::Reader<DisparityType>>(
          participant, "rt/stereo/disparity", "sensor_data",
          dds::SampleLimit(dds::SampleBytes(4096ull * 4096 * 4)));
    }
    stereo_msgs::msg::dds_::DisparityImage_ frame;
    std::cout << "READY probe" << std::endl;
    nav_msgs::msg::dds_::OccupancyGrid_ grid;
    xhmap_msgs::msg::dds_::ObstacleArray_ array;
    diagnostic_msgs::msg::dds_::DiagnosticArray_ diag;
    int grid_count = 0, track_count = 0;
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(duration_s * 1000));
    while (!stop.stopped() && std::chrono::steady_clock::now() < end) {
      grids.Wait(std::chrono::milliseconds(50));
      while (grids.Take(grid)) {
        int occ_ok = 0, free_ok = 0;
        for (const auto& d : occupied) occ_ok += DiscOccupied(grid, d);
        for (const auto& p : free_points) free_ok += CellAt(grid, p.x, p.y) == 0;
        std::printf("GRID n=%d stamp=%d.%09u occupied=%d/%zu free=%d/%zu size=%ux%u outside=%d\n",
                    ++grid_count, grid.header().stamp().sec(), grid.header().stamp().nanosec(),
                    occ_ok, occupied.size(), free_ok, free_points.size(), grid.info().width(),
                    grid.info().height(), OccupiedOutside(grid, occupied, margin_m));
        if (cells) PrintCells(grid);
        std::fflush(stdout);
        if (max_grids > 0 && grid_count >= max_grids) return 0;
      }
      while (disparities && disparities->Take(frame)) {
        std::printf("DISPARITY stamp=%d.%09u bytes=%zu size=%ux%u f=%.3f t=%.4f\n",
                    frame.header().stamp().sec(), frame.header().stamp().nanosec(),
                    dds::SerializeToBytes<DisparityType>(frame).size(), frame.image().width(),
                    frame.image().height(), frame.f(), frame.t());
        std::fflush(stdout);
      }
      while (tracks.Take(array)) {
        std::printf("TRACKS n=%d", ++track_count);
        for (const auto& o : array.obstacles()) {
          std::printf(" %u:%.3f:%.3f", o.id(), o.position().x(), o.position().y());
        }
        std::printf("\n");
        std::fflush(stdout);
      }
      while (diagnostics.Take(diag)) {
        for (const auto& s : diag.status()) {
          std::string tilt = "-", bad = "-", rate = "-";
          for (const auto& kv : s.values()) {
            if (kv.key() == "tilt") tilt = kv.value();
            if (kv.key() == "bad_samples") bad = kv.value();
            if (kv.key() == "rate_hz") rate = kv.value();
          }
          for (char& c : tilt) c = c == ' ' ? '_' : c;
          std::string all;
          for (const auto& kv : s.values()) {
            std::string v = kv.value();
            for (char& c : v) c = c == ' ' ? '_' : c;
            all += " " + kv.key() + "=" + v;
          }
          std::printf("DIAG name=%s level=%d tilt=%s bad=%s rate=%s |%s\n", s.name().c_str(),
                      s.level(), tilt.c_str(), bad.c_str(), rate.c_str(), all.c_str());
          std::fflush(stdout);
        }
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "xhmap_service_probe: " << e.what() << "\n";
    return 4;
  }
}
