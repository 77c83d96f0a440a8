# Issue 10: roll_130mps_alpha25 with the throttle held at trim, so the speed
# decays through the maneuver (to about 35 m/s) and the control effectiveness
# (proportional to the dynamic pressure) falls more than tenfold.
name: roll-130mps-alpha25-trim-throttle
description: >-
  Trim at 130 m/s, 1500 m; throttle held at trim; pull alpha to 25 deg by 3 s
  and hold it; from 5 s roll about the velocity vector at 40 deg/s (1 s rise,
  3.5 s hold, 1 s arrest); sideslip held at 0.
aircraft: f16_tp1538
initial: {vt_mps: 130, alt_m: 1500}
duration_s: 20
throttle: trim
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 25]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5, 0], [6, 40], [9.5, 40], [10.5, 0]]}
