// xhmap-grid-viewer: shows the live occupancy grid and the tracks in the
// terminal.
//
//   xhmap-grid-viewer [--topic rt/obstacles/grid] [--domain N]
//                     [--transport default] [--profiles FILE]
//                     [--frames N] [--timeout S] [--plain]
//                     [--snapshots DIR] [--snapshot-period S]
// With --snapshots it also writes DIR/disc_map.png while the obstacle
// service publishes rt/obstacles/disc_map (publish_disc_map).
// Exits 0 after N grids (or on Ctrl-C), 3 when no grid arrives within the
// timeout, 2 on bad arguments, 4 on a DDS or any other error (the message
// says which).

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "ImagePubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "XHMapPubSubTypes.h"
#include "clients/grid_viewer/grid_text.h"
#include "clients/grid_viewer/snapshots.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/grid_messages/grid_messages.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kExitError = 4;

struct Args {
  std::string topic = "rt/obstacles/grid";
  int domain = -1;  // -1: ROS_DOMAIN_ID
  std::string transport = xhmap::dds::kDefaultTransport;
  std::string profiles;
  int frames = 0;          // 0: until stopped
  double timeout_s = 0.0;  // 0: wait forever
  bool plain = false;
  std::string snapshots;  // folder for grid.png / xhmap.png, empty: none
  double snapshot_period_s = 2.0;
};

// The --help text before the options.
constexpr char kDescription[] =
    "Shows nav_msgs/OccupancyGrid samples as text: forward is up, '#' occupied,\n"
    "'+' possibly occupied, '.' free, blank unknown, '^' the robot, and below it the\n"
    "tracks of rt/obstacles/tracks. With --snapshots, writes DIR/grid.png (with the\n"
    "tracks), DIR/xhmap.png (from rt/obstacles/xhmap) and DIR/disc_map.png (from\n"
    "rt/obstacles/disc_map, when published) every S seconds.\n"
    "Exit: 0 after N grids or on Ctrl-C, 2 bad arguments, 3 no grid within the\n"
    "timeout, 4 a DDS or other error.";

void Show(const nav_msgs::msg::dds_::OccupancyGrid_& g, int count, bool plain,
          const std::vector<xhmap::clients::TrackLine>* tracks) {
  xhmap::clients::GridView view;
  if (!xhmap::clients::ViewOfMessage(g, &view)) {
    std::cout << "grid " << count << ": data size " << g.data().size()
              << " != width*height, skipped" << std::endl;
    return;
  }
  std::string out;
  if (!plain) out += "\x1b[H\x1b[2J";
  char head[200];
  std::snprintf(head, sizeof head, "grid %d  t=%d.%09u  %ux%u cells @ %.3f m  frame %s\n", count,
                g.header().stamp().sec(), g.header().stamp().nanosec(), g.info().width(),
                g.info().height(), g.info().resolution(), g.header().frame_id().c_str());
  out += head;
  for (const auto& line : xhmap::clients::DrawGrid(view, 78, 40)) out += "|" + line + "|\n";
  if (tracks != nullptr) {
    out += "tracks (rt/obstacles/tracks): " + std::to_string(tracks->size()) + "\n";
    for (const auto& t : *tracks) out += "  " + xhmap::clients::FormatTrack(t) + "\n";
  }
  std::cout << out << std::flush;
}

int Main(int argc, char** argv) {
  Args args;
  CLI::App app(kDescription, "xhmap-grid-viewer");
  app.add_option("--topic", args.topic, "DDS topic of the grids")->capture_default_str();
  xhmap::program::AddDomainOption(app, &args.domain, "ROS_DOMAIN_ID");
  xhmap::program::AddTransportOption(app, &args.transport);
  xhmap::program::AddProfilesOption(app, &args.profiles);
  app.add_option("--frames", args.frames, "exit after N grids (default 0: until Ctrl-C)")
      ->check(xhmap::program::AtLeast(0));
  app.add_option("--timeout", args.timeout_s,
                 "exit 3 when no grid arrives for S seconds (default 0: wait forever)")
      ->check(xhmap::program::NonNegative());
  app.add_flag("--plain", args.plain, "no screen clearing (always so when not a terminal)");
  app.add_option("--snapshots", args.snapshots, "write grid.png and xhmap.png into DIR");
  app.add_option("--snapshot-period", args.snapshot_period_s, "seconds between snapshots")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  if (!isatty(STDOUT_FILENO)) args.plain = true;

  xhmap::dds::StopSignal stop;
  xhmap::dds::Participant participant(xhmap::dds::RosParticipantOptions(
      xhmap::dds::ReadRosEnvironment(), args.domain, args.transport, args.profiles,
      "xhmap_grid_viewer", xhmap::dds::SecurityConfig{"/xhmap/viewer", ""}));
  namespace dds = xhmap::dds;
  const dds::RosGraph graph(participant, dds::NodeNamespace(""), "viewer");
  dds::Reader<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> reader(
      participant, args.topic, "map", dds::SampleLimit(dds::kGridMaxSampleBytes));
  const auto interrupt = stop.OnStop([&reader] { reader.Interrupt(); });
  dds::Reader<xhmap_msgs::msg::dds_::XHMap_PubSubType> xhmap_reader(
      participant, "rt/obstacles/xhmap", "default", dds::SampleLimit(dds::kXhMapMaxSampleBytes));
  dds::Reader<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType> tracks_reader(
      participant, "rt/obstacles/tracks", "default", dds::SampleLimit(dds::kTracksMaxSampleBytes));
  dds::Reader<sensor_msgs::msg::dds_::Image_PubSubType> disc_map_reader(
      participant, dds::TopicName("", dds::kDiscMapTopic), "default",
      dds::SampleLimit(dds::kDiscMapMaxSampleBytes));
  sensor_msgs::msg::dds_::Image_ disc_map_msg;
  cv::Mat disc_map;
  bool have_disc_map = false;
  xhmap_msgs::msg::dds_::ObstacleArray_ tracks;
  std::vector<xhmap::pictures::TrackMark> track_marks;
  std::vector<xhmap::clients::TrackLine> track_lines;
  bool have_tracks = false;
  xhmap_msgs::msg::dds_::XHMap_ xhmap_msg;
  xhmap::grid::XhMap xh_map;
  xhmap::grid::OccupancyGrid core_grid;
  bool have_map = false;
  auto next_snapshot = std::chrono::steady_clock::now();
  nav_msgs::msg::dds_::OccupancyGrid_ grid;
  int count = 0;
  auto last = std::chrono::steady_clock::now();
  while (!stop.stopped()) {
    reader.Wait(std::chrono::milliseconds(200));
    while (xhmap_reader.Take(xhmap_msg))
      have_map = xhmap::grid::FromXHMapMessage(xhmap_msg, xh_map);
    while (disc_map_reader.Take(disc_map_msg)) {
      if (xhmap::clients::FromMonoImageMessage(disc_map_msg, disc_map)) have_disc_map = true;
    }
    bool new_tracks = false;
    while (tracks_reader.Take(tracks)) new_tracks = true;
    if (new_tracks) {
      xhmap::clients::FromTracksMessage(tracks, track_marks, track_lines);
      have_tracks = true;
    }
    while (reader.Take(grid)) {
      Show(grid, ++count, args.plain, have_tracks ? &track_lines : nullptr);
      const auto now = std::chrono::steady_clock::now();
      if (!args.snapshots.empty() && now >= next_snapshot &&
          xhmap::grid::FromOccupancyGridMessage(grid, core_grid)) {
        xhmap::clients::WriteSnapshots(args.snapshots, core_grid, have_map ? &xh_map : nullptr,
                                       track_marks);
        if (have_disc_map) xhmap::clients::WriteDiscMapSnapshot(args.snapshots, disc_map);
        next_snapshot =
            now + std::chrono::milliseconds(static_cast<int>(args.snapshot_period_s * 1000));
      }
      last = std::chrono::steady_clock::now();
      if (args.frames > 0 && count >= args.frames) return 0;
    }
    if (args.timeout_s > 0 &&
        std::chrono::steady_clock::now() - last > std::chrono::duration<double>(args.timeout_s)) {
      std::cerr << "xhmap-grid-viewer: no grid on " << args.topic << " for " << args.timeout_s
                << " s\n";
      return 3;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-grid-viewer", kExitError,
                                     [&] { return Main(argc, argv); });
}
