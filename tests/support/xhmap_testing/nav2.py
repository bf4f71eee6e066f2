"""How Nav2's costmap static layer reads nav_msgs/OccupancyGrid cells
(nav2_costmap_2d StaticLayer::interpretValue), with the parameters' defaults
of nav2_costmap_2d's Costmap2DROS. A consumer-side model for tests: a grid is
usable by Nav2 as shipped when every obstacle cell reads LETHAL_OBSTACLE."""
from dataclasses import dataclass

# nav2_costmap_2d/cost_values.hpp
NO_INFORMATION = 255
LETHAL_OBSTACLE = 254
INSCRIBED_INFLATED_OBSTACLE = 253
FREE_SPACE = 0


@dataclass(frozen=True)
class StaticLayerParameters:
    track_unknown_space: bool = False
    lethal_cost_threshold: int = 100
    inscribed_obstacle_cost_value: int = 99
    unknown_cost_value: int = 255
    trinary_costmap: bool = True


DEFAULTS = StaticLayerParameters()


def interpret_value(cell, p=DEFAULTS):
    """The cost Nav2 gives an OccupancyGrid cell value (int8, -1 unknown).
    The layer reads the cell as an unsigned byte, so -1 is 255."""
    value = cell & 0xFF
    lethal = max(0, min(p.lethal_cost_threshold, 100))
    if value == p.unknown_cost_value:
        return NO_INFORMATION if p.track_unknown_space else FREE_SPACE
    if value == p.inscribed_obstacle_cost_value:
        return INSCRIBED_INFLATED_OBSTACLE
    if value >= lethal:
        return LETHAL_OBSTACLE
    if p.trinary_costmap:
        return FREE_SPACE
    return int(value / lethal * LETHAL_OBSTACLE)
