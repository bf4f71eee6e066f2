# Tilt service: roll and pitch of base_link (REP-103: x forward, y left,
# z up; roll positive = left side up, pitch positive = nose down), published
# as a sensor_msgs/Imu on rt/tilt/imu. Angles here are in degrees.

dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""
  # DDS Security, on with ROS_SECURITY_ENABLE=true (README, Secure deployment):
  # this service's enclave, and the keystore used when ROS_SECURITY_KEYSTORE
  # is empty.
  security:
    enclave: /xhmap/tilt
    keystore: ""

tilt:
  rate_hz: 50            # [Hz] samples per second
  # header.frame_id of the Imu; its orientation and acceleration are given in
  # base_link's axes (the mounting below applied).
  frame_id: imu_link
  # Parent of frame_id in the static transform sent once on rt/tf_static
  # (the IMU at mounting.xyz_m in it, no rotation: the readings already have
  # its axes), so RViz can place the IMU.
  base_frame: base_link
  source: simulated      # simulated | csv | iio | mcap

  # Simulated: angle = offset + amplitude * sin(2 pi f t + phase) plus Gaussian
  # noise, seeded. These values hold the demo camera's fixed mounting
  # (config/scenes/demo.yaml: roll 0, pitch 0.1 rad = 5.7296 deg).
  simulated:
    roll: {offset_deg: 0, amplitude_deg: 0, frequency_hz: 0.1, phase_deg: 0}
    pitch: {offset_deg: 5.7296, amplitude_deg: 0, frequency_hz: 0.05, phase_deg: 0}
    noise_deg: 0.05
    seed: 1
    lag_s: 0               # a sample at t reports the tilt of t - lag_s (a lagging filter) [s]

  # Replay of a log in real time. Header 't,roll,pitch' (s, rad, rad) or
  # 't,ax,ay,az' (s, m/s^2); '#' lines are comments. Relative paths are taken
  # from the working folder.
  csv:
    path: tilt_log.csv
    loop: true

  # A recording's rt/tilt/imu (xhmap-record or rosbag2 MCAP) played back as
  # recorded, on the clock the camera's replay of the same file uses; the
  # samples were filtered when recorded (README, "Replay"). A given section
  # is checked even when not chosen, so it is only shown here:
  # mcap: {path: run.mcap, topic: /tilt/imu, rate: 1.0, loop: false}

  # Linux IIO accelerometer: either the device folder or its 'name' attribute
  # (searched below devices_root).
  iio:
    device: "/sys/bus/iio/devices/iio:device0"
    # name: lis3dh
    # devices_root: /sys/bus/iio/devices

  # How the sensor's axes sit in base_link (URDF rpy: roll about x, then pitch
  # about y, then yaw about z, fixed axes), or a row-major 3x3 rotation
  # 'matrix' taking sensor vectors to base_link: matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1].
  # xyz_m: where the sensor sits in base_frame [m] (default the origin); the
  # demo's IMU is on the camera, 0.6 m up (config/scenes/demo.yaml).
  mounting: {xyz_m: [0, 0, 0.6], roll_deg: 0, pitch_deg: 0, yaw_deg: 0}

  # First-order low-pass on roll and pitch, and the variance estimate.
  filter:
    cutoff_hz: 2.0                 # 0 turns smoothing off; below rate_hz / 2
    variance_time_constant_s: 2.0  # memory of the noise estimate
    initial_std_deg: 2.0           # assumed noise before any data
    min_std_deg: 0.05              # floor of the reported standard deviation
    max_accel_deviation_mps2: 0    # refuse readings with | |a| - g | above this; 0 = off
