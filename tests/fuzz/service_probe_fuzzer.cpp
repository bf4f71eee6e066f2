// Bytes of an rt/obstacles/grid sample through the checks of
// tests/services/service_probe.cpp, the watcher of the multi-process
// service tests: CellAt, DiscOccupied and OccupiedOutside with the discs
// and free points of the default scene. They are file-local helpers of the
// probe's main file, so that file is compiled in here with its main()
// renamed.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

// The probe's own includes first, so that the renaming below touches its
// main() alone.
#include "DiagnosticArrayPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/grid/cell_values.h"

#define main xhmap_service_probe_main
#include "tests/services/service_probe.cpp"
#undef main

#include "services/common/dds/checked_type.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nav_msgs::msg::dds_::OccupancyGrid_ grid;
  if (xhmap::dds::DeserializeBytes<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(
          data, size, grid, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  const std::vector<Disc> occupied = {{2.0, 0.6, 0.3}, {3.5, -0.8, 0.4}};
  const std::vector<Disc> free_points = {{1.2, 0.0, 0.0}, {2.5, -0.2, 0.0}};
  int found = 0;
  for (const Disc& d : occupied) found += DiscOccupied(grid, d);
  for (const Disc& p : free_points) found += CellAt(grid, p.x, p.y) == 0;
  found += OccupiedOutside(grid, occupied, 0.2);
  xhmap::fuzz::Keep(found);
  return 0;
}
