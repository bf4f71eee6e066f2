// xhmap-grid-demo: publishes a ROS-shaped nav_msgs/OccupancyGrid with two
// moving round obstacles on rt/obstacles/grid (map QoS), so a viewer, rclpy
// or RViz can be checked against a known picture without cameras.
//
//   xhmap-grid-demo [--domain N] [--transport default] [--profiles FILE]
//                   [--rate HZ] [--frames N]
// Exits 0 after N grids (or on Ctrl-C), 2 on bad arguments, 4 on a DDS or
// any other error (the message says which).

#include <chrono>
#include <cmath>
#include <iostream>
#include <string>

#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kWidth = 120;           // [cells] along x (forward)
constexpr int kHeight = 100;          // [cells] along y (left)
constexpr float kResolution = 0.05f;  // [m/cell]

constexpr int kExitError = 4;

// Fills 'grid' for time 't' [s]: free floor within a 60 degree field of view,
// two discs of 0.2 m radius moving across, unknown behind them and outside.
void FillGrid(double t, nav_msgs::msg::dds_::OccupancyGrid_& grid) {
  const double ax = 3.0, ay = 1.2 * std::sin(0.5 * t);
  const double bx = 4.5 + 0.8 * std::sin(0.3 * t), by = -1.0;
  auto& data = grid.data();
  data.assign(kWidth * kHeight, static_cast<uint8_t>(-1));
  for (int r = 0; r < kHeight; ++r) {
    for (int c = 0; c < kWidth; ++c) {
      const double x = (c + 0.5) * kResolution;
      const double y = (r + 0.5) * kResolution - kHeight * kResolution / 2;
      if (std::abs(std::atan2(y, x)) > 0.52) continue;
      const double da = std::hypot(x - ax, y - ay), db = std::hypot(x - bx, y - by);
      int8_t v = 0;
      if (da < 0.2 || db < 0.2) v = 100;
      data[r * kWidth + c] = static_cast<uint8_t>(v);
    }
  }
  grid.header().stamp().sec(static_cast<int32_t>(t));
  grid.header().stamp().nanosec(static_cast<uint32_t>((t - std::floor(t)) * 1e9));
}

int Main(int argc, char** argv) {
  int domain = -1, frames = 0;
  double rate_hz = 5.0;
  std::string transport = xhmap::dds::kDefaultTransport, profiles;
  CLI::App app(
      "Publishes a nav_msgs/OccupancyGrid with two moving round obstacles on\n"
      "rt/obstacles/grid (map QoS).\n"
      "Exit: 0 after N grids or on Ctrl-C, 2 bad arguments, 4 a DDS or other error.",
      "xhmap-grid-demo");
  xhmap::program::AddDomainOption(app, &domain, "ROS_DOMAIN_ID");
  xhmap::program::AddTransportOption(app, &transport);
  xhmap::program::AddProfilesOption(app, &profiles);
  app.add_option("--rate", rate_hz, "grids per second, at most 100")
      ->check(xhmap::program::Positive())
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--frames", frames, "exit after N grids (default 0: until Ctrl-C)")
      ->check(xhmap::program::AtLeast(0));
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;

  xhmap::dds::StopSignal stop;
  xhmap::dds::Participant participant(
      xhmap::dds::RosParticipantOptions(xhmap::dds::ReadRosEnvironment(), domain, transport,
                                        profiles, "xhmap_grid_demo", xhmap::dds::SecurityConfig{}));
  xhmap::dds::Writer<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> writer(
      participant, "rt/obstacles/grid", "map");
  nav_msgs::msg::dds_::OccupancyGrid_ grid;
  grid.header().frame_id("base_link");
  grid.info().resolution(kResolution);
  grid.info().width(kWidth);
  grid.info().height(kHeight);
  grid.info().origin().position().y(-kHeight * kResolution / 2);
  const auto start = std::chrono::steady_clock::now();
  for (int n = 0; !stop.stopped() && (frames == 0 || n < frames); ++n) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    FillGrid(t, grid);
    writer.Write(grid);
    stop.WaitFor(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / rate_hz)));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-grid-demo", kExitError,
                                     [&] { return Main(argc, argv); });
}
