# The paper's high-alpha stability-axis roll (section 3.2).
name: stability-axis-roll
description: >-
  Trim at 152.4 m/s, 1000 m; pull alpha from trim to 30 deg by 3 s; from 5 s
  roll 180 deg about the velocity vector (mu_dot: 1 s rise, 30 deg/s held 5 s,
  1 s arrest); sideslip held at 0; alpha back to trim at 18 s.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 20
throttle: {interp: linear, points: [[0, trim], [1, 1]]}   # full power, as in the paper
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 30], [14, 30], [18, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5, 0], [6, 30], [11, 30], [12, 0]]}
