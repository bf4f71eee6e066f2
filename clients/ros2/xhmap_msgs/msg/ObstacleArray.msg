# The tracked obstacles of one frame.
std_msgs/Header header
xhmap_msgs/Obstacle[] obstacles
