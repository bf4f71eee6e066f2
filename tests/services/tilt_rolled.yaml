# Tilt service for the tilt-kill scenario: the rolled scene camera's
# mounting (roll 4 deg, pitch 0.1 rad) with a little noise.
dds:
  transport: localhost
tilt:
  rate_hz: 50
  source: simulated
  simulated:
    roll: {offset_deg: 4.0, amplitude_deg: 0}
    pitch: {offset_deg: 5.7296, amplitude_deg: 0}
    noise_deg: 0.05
    seed: 3
