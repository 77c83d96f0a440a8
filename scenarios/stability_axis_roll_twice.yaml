# The paper's roll flown twice in one run (issue 10's diagnosis of max |beta|): the
# second 180 deg roll asks the network for what it has already learned in the first.
name: stability-axis-roll-twice
description: >-
  Trim at 152.4 m/s, 1000 m, full power; alpha to 30 deg by 3 s; two rolls about
  the velocity vector at 30 deg/s (5-12 s and 15-22 s, 180 deg each); sideslip
  held at 0; alpha back to trim at 28 s.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 30
throttle: {interp: linear, points: [[0, trim], [1, 1]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 30], [24, 30], [28, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5, 0], [6, 30], [11, 30], [12, 0], [15, 0], [16, 30],
                                        [21, 30], [22, 0]]}
