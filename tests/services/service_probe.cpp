// Watches a running obstacle service for the multi-process service tests:
// prints one line per grid, track list and diagnostics message, with the
// grid checked against expected occupied discs and free points.
//
//   xhmap_service_probe --domain N [--duration S] [--max-grids K]
//       [--occupied X,Y,R]... [--free X,Y]... [--margin M]
// Lines:
//   GRID n=K stamp=T occupied=A/B free=C/D size=WxH outside=E
//     (E: occupied cells, value >= 50, farther than 'margin' from every
//     expected disc: false obstacles, e.g. floor left in the grid)
//   TRACKS n=K id:x:y ...
//   DIAG name=NAME level=L tilt=... bad=N rate=R
// Exit: 0 after the duration or K grids, 2 bad arguments, 4 DDS error.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "DiagnosticArrayPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/grid/cell_values.h"

namespace {

struct Disc {
  double x, y, r;
};

bool ParseNumbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item =
        text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    try {
      std::size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) return false;
    } catch (const std::exception&) {
      return false;
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return true;
}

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

bool DiscOccupied(const nav_msgs::msg::dds_::OccupancyGrid_& g, const Disc& d) {
  const double res = g.info().resolution();
  // Half-cell steps across the disc: none for a resolution that gives no
  // step or too many (a received grid can claim any).
  if (!(res > 0.0) || !(d.r / res < 1e4)) return false;
  for (double dx = -d.r; dx <= d.r; dx += res / 2) {
    for (double dy = -d.r; dy <= d.r; dy += res / 2) {
      if (dx * dx + dy * dy <= d.r * d.r &&
          xhmap::grid::IsShownOccupied(CellAt(g, d.x + dx, d.y + dy))) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1, max_grids = 0;
  double duration_s = 30.0;
  double margin_m = 0.2;
  std::vector<Disc> occupied;
  std::vector<Disc> free_points;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "xhmap_service_probe: " << key << " needs a value\n";
      return 2;
    }
    const std::string value = argv[++i];
    std::vector<double> v;
    if (key == "--domain" && ParseNumbers(value, v) && v.size() == 1) {
      domain = static_cast<int>(v[0]);
    } else if (key == "--duration" && ParseNumbers(value, v) && v.size() == 1) {
      duration_s = v[0];
    } else if (key == "--max-grids" && ParseNumbers(value, v) && v.size() == 1) {
      max_grids = static_cast<int>(v[0]);
    } else if (key == "--margin" && ParseNumbers(value, v) && v.size() == 1) {
      margin_m = v[0];
    } else if (key == "--occupied" && ParseNumbers(value, v) && v.size() == 3) {
      occupied.push_back({v[0], v[1], v[2]});
    } else if (key == "--free" && ParseNumbers(value, v) && v.size() == 2) {
      free_points.push_back({v[0], v[1], 0.0});
    } else {
      std::cerr << "xhmap_service_probe: bad option " << key << " " << value << "\n";
      return 2;
    }
  }
  if (domain < 0) {
    std::cerr << "xhmap_service_probe: --domain is required\n";
    return 2;
  }
  xhmap::dds::StopSignal stop;
  try {
    xhmap::dds::ParticipantOptions options;
    options.domain_id = domain;
    options.name = "xhmap_service_probe";
    xhmap::dds::Participant participant(options);
    namespace dds = xhmap::dds;
    dds::Reader<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> grids(
        participant, "rt/obstacles/grid", "map", dds::SampleLimit(dds::kGridMaxSampleBytes));
    dds::Reader<xhmap_msgs::msg::dds_::ObstacleArray_PubSubType> tracks(
        participant, "rt/obstacles/tracks", "default",
        dds::SampleLimit(dds::kTracksMaxSampleBytes));
    dds::Reader<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType> diagnostics(
        participant, "rt/diagnostics", "default",
        dds::SampleLimit(dds::kDiagnosticsMaxSampleBytes));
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
        std::fflush(stdout);
        if (max_grids > 0 && grid_count >= max_grids) return 0;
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
