# A shortened stability-axis roll for the test suite: the paper's maneuver
# compressed to 10 s (alpha to 25 deg, a 90 deg roll at 30 deg/s).
name: short-stability-axis-roll
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 10
throttle: {interp: linear, points: [[0, trim], [1, 1]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [2.5, 25], [7, 25], [9.5, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[3, 0], [4, 30], [6, 30], [7, 0]]}
