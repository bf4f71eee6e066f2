#ifndef XHMAP_GRID_CELL_VALUES_H_
#define XHMAP_GRID_CELL_VALUES_H_

#include <cstdint>

// The one definition of what a grid cell holds, for every producer and
// consumer of rt/obstacles/grid.
namespace xhmap::grid {

// Cell values follow nav_msgs/OccupancyGrid: occupancy probabilities are in
// the range [0, 100], unknown is -1.
inline constexpr std::int8_t kOccupancyUnknown = -1;
inline constexpr std::int8_t kOccupancyFree = 0;
inline constexpr std::int8_t kOccupancyMax = 100;

// What the obstacle service writes for a cell it judged an obstacle. By
// default (trinary) every obstacle cell is kOccupancyMax: Nav2's static
// layer with its default parameters (lethal_cost_threshold 100,
// trinary_costmap true) takes 100 as lethal and anything from 1 to 99 as
// free. Graded grids (evidence.cell_values: graded) rise from
// kOccupancyObstacleMin with the evidence (services/obstacle/xh/evidence.h)
// to kOccupancyMax, for consumers that read a probability; the service
// writes nothing in 1..64 either way.
inline constexpr std::int8_t kOccupancyObstacle = kOccupancyMax;
inline constexpr std::int8_t kOccupancyObstacleMin = 65;

// Readers (the viewer, the probes) show and count a cell as occupied from
// this value on: more likely occupied than not. For the service's grids it
// selects the same cells as kOccupancyObstacleMin; it also reads graded
// grids of other producers the way a person would.
inline constexpr std::int8_t kOccupancyShownOccupiedMin = 50;

inline constexpr bool IsShownOccupied(int value) { return value >= kOccupancyShownOccupiedMin; }

}  // namespace xhmap::grid

#endif  // XHMAP_GRID_CELL_VALUES_H_
