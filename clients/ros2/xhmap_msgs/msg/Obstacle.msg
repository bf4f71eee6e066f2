# One tracked obstacle in base_link (REP-103: x forward, y left, z up).
uint32 id
geometry_msgs/Point position          # [m]
float64[9] position_covariance        # row-major [m^2]
geometry_msgs/Vector3 velocity        # [m/s]
float64[9] velocity_covariance        # row-major [m^2/s^2]
geometry_msgs/Vector3 size            # [m] extent along x, y, z
uint32 detection_count
float64 age                           # [s] since first detection
