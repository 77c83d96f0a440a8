# Closed loop only: 'trim' as a constant and inside points, a plain number.
name: alpha-tracking
description: >
  Hold the trimmed sideslip while alpha ramps up and back to trim.
aircraft: f16_tp1538
initial: {vt_mps: 120.0, alt_m: 3000.0}
duration_s: 20
commands:
  alpha_deg: {interp: linear, points: [[0, trim], [5, 25], [15, 25], [18, trim]]}
  beta_deg: trim
  mu_dot_dps: 0
