# The example of the scenario format: open-loop doublets and closed-loop commands.
name: elevator-doublet
description: optional free text
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  elevator_deg: {interp: step, points: [[0, 0], [1, -2], [1.5, 2], [2, 0]]}
  aileron_deg:  {interp: step, points: [[0, 0], [3, 5], [3.5, 0]]}
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 30], [16, 30], [18, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[0, 0], [5, 0], [6, 30], [9, 30], [10, 0]]}
