# Tilt service of the paper preset: the paper's tilt sensor gives roll (for
# roll compensation) and pitch (sent to the floor band's base). Simulated
# here at the demo camera's mounting, 0.1 rad (5.73 deg) nose down; the
# schema is in ../tilt.yaml.
dds:
  transport: default     # default | localhost | udp | discovery_client
  namespace: ""
  security:
    enclave: /xhmap/tilt
    keystore: ""
tilt:
  rate_hz: 50            # [Hz] samples per second
  frame_id: imu_link
  base_frame: base_link
  source: simulated
  simulated:
    roll: {offset_deg: 0, amplitude_deg: 0, frequency_hz: 0.1, phase_deg: 0}
    pitch: {offset_deg: 5.7296, amplitude_deg: 0, frequency_hz: 0.05, phase_deg: 0}
    noise_deg: 0.05
    seed: 1
    lag_s: 0               # a sample at t reports the tilt of t - lag_s (a lagging filter) [s]
  mounting: {xyz_m: [0, 0, 0.6], roll_deg: 0, pitch_deg: 0, yaw_deg: 0}
  filter:
    cutoff_hz: 2.0
    variance_time_constant_s: 2.0
    initial_std_deg: 2.0
    min_std_deg: 0.05
    max_accel_deviation_mps2: 0
