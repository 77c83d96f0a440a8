# The same controller code on a stock JSBSim aircraft: only its profile
# (aircraft/c172x.yaml) and a design point change.
name: c172x-coordinated-roll
description: >-
  Stock c172x trimmed at 50 m/s, 1000 m. Gentle coordinated rolls about the
  velocity vector: bank 30 deg right at 10 deg/s, hold, roll back to wings
  level; alpha held at trim, sideslip at 0.
aircraft: c172x
initial: {vt_mps: 50, alt_m: 1000}
duration_s: 20
commands:
  alpha_deg: trim
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[2, 0], [3, 10], [4.5, 10], [5.5, 0], [10, 0], [11, -10], [12.5, -10], [13.5, 0]]}
controller:
  design: {vt_mps: 50, alt_m: 1000}
  # its design point's K_p: it flies no high-alpha maneuver
  inner: {speed_ratio: 1}
  schedule: {vt_mps: [45, 50, 55, 60], alt_m: 1000}   # p_sched
