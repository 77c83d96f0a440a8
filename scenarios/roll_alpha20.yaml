# A maneuver the controller settings were not tuned on: lower alpha, faster roll,
# different start speed.
name: roll-alpha20-45dps
description: >-
  Trim at 130 m/s, 2000 m; full power; pull alpha to 20 deg by 2.5 s; from 4 s
  roll 180 deg about the velocity vector at 45 deg/s (0.75 s rise, 3.25 s
  hold, 0.75 s arrest); sideslip held at 0; alpha back to trim at 14 s.
aircraft: f16_tp1538
initial: {vt_mps: 130, alt_m: 2000}
duration_s: 16
throttle: {interp: linear, points: [[0, trim], [1, 1]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [2.5, 20], [10, 20], [14, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[4, 0], [4.75, 45], [8, 45], [8.75, 0]]}
