# Tilt service for the service tests: the scene camera's mounting (roll 0,
# pitch 0.1 rad) with a little noise.
dds:
  transport: localhost
tilt:
  rate_hz: 50
  frame_id: test_imu_link   # not the default: the frames scenario checks it
  source: simulated
  simulated:
    roll: {offset_deg: 0, amplitude_deg: 0}
    pitch: {offset_deg: 5.7296, amplitude_deg: 0}
    noise_deg: 0.05
    seed: 3
  mounting: {xyz_m: [0.05, -0.01, 0.62]}   # the frames scenario checks it
