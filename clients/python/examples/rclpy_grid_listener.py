#!/usr/bin/env python3
"""The xhmap grid in a plain rclpy node, for teams that run ROS 2.

Needs a sourced ROS 2 installation (Humble or later, any RMW), so it is not
run by this project's tests, which work without ROS. Our services publish
rt/obstacles/grid with the ROS 2 type layout, so ROS 2 sees it as
/obstacles/grid of type nav_msgs/msg/OccupancyGrid. The QoS must match the
"map" profile: reliable, transient local, keep last 1 (a late subscriber
gets the last grid).

    ROS_DOMAIN_ID=0 python3 rclpy_grid_listener.py
"""
import rclpy
from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

MAP_QOS = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                     reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class GridListener(Node):
    def __init__(self):
        super().__init__("xhmap_grid_listener")
        self.create_subscription(OccupancyGrid, "obstacles/grid", self.on_grid, MAP_QOS)

    def on_grid(self, grid):
        cells = grid.data  # int8 values: -1 unknown, 0 free, 1..100 occupied probability
        self.get_logger().info("%dx%d at %.3f m: occupied=%d free=%d unknown=%d" % (
            grid.info.width, grid.info.height, grid.info.resolution,
            sum(1 for v in cells if v >= 50), sum(1 for v in cells if v == 0),
            sum(1 for v in cells if v < 0)))


def main():
    rclpy.init()
    node = GridListener()
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
