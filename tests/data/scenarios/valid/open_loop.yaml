# Open loop only: every surface channel, block-style points, plain numbers, an absolute throttle.
name: rudder-and-throttle
aircraft: f16_tp1538
initial:
  vt_mps: 150
  alt_m: 0
  psi_deg: 90
duration_s: 1e1
surfaces:
  elevator_deg: -0.5
  aileron_deg: {interp: linear, points: [[2, 0], [3, 4], [4, 0]]}
  rudder_deg:
    interp: smooth
    points:
      - [1, 0]
      - [2, 3]
throttle: 0.1
