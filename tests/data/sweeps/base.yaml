# A short closed-loop maneuver for the sweep tests: pull to alpha 10 deg and
# start a roll, with an elevator fault at 1 s.
name: short-pull
aircraft: f16_tp1538
initial: {vt_mps: 150, alt_m: 1000}
duration_s: 3
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [2, 10], [2.5, trim]]}
  beta_deg: trim
  mu_dot_dps: {interp: smooth, points: [[1, 0], [2, 20]]}
faults:
  - {type: effectiveness, surface: elevator, scale: 1.0, time_s: 1}
