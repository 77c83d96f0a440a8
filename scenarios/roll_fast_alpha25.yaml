# A maneuver the controller settings were not tuned on: faster start, alpha 25
# deg, a 360 deg roll.
name: roll-alpha25-360
description: >-
  Trim at 180 m/s, 1000 m; full power; pull alpha to 25 deg by 3 s; from 4 s
  roll 360 deg about the velocity vector at 40 deg/s (1 s rise, 8 s hold, 1 s
  arrest); sideslip held at 0; alpha back to trim at 18 s.
aircraft: f16_tp1538
initial: {vt_mps: 180, alt_m: 1000}
duration_s: 20
throttle: {interp: linear, points: [[0, trim], [1, 1]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 25], [15, 25], [18, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[4, 0], [5, 40], [13, 40], [14, 0]]}
