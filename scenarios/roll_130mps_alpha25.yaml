# Issue 10: the paper's stability-axis roll (stability_axis_roll.yaml) a short
# step away from the one the settings were searched on: from 130 m/s, 1500 m,
# alpha 25 deg held to the end, a 40 deg/s roll.  The shipped GRBFN's
# adaptation oscillated here on the first-order actuators.
name: roll-130mps-alpha25
description: >-
  Trim at 130 m/s, 1500 m; full power; pull alpha to 25 deg by 3 s and hold it;
  from 5 s roll about the velocity vector at 40 deg/s (1 s rise, 3.5 s hold,
  1 s arrest); sideslip held at 0.
aircraft: f16_tp1538
initial: {vt_mps: 130, alt_m: 1500}
duration_s: 20
throttle: {interp: linear, points: [[0, trim], [1, 1]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 25]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5, 0], [6, 40], [9.5, 40], [10.5, 0]]}
