# Closed-loop doublets for a controller that is not the paper's: the example
# PID of examples/pid_controller.py (docs/controller.md, "Bring your own controller").
# doublet.yaml is open loop (surface offsets, no commands), so this scenario
# gives the PID something to track at the same 152.4 m/s, 1000 m trim: an
# alpha doublet (trim 2.56 deg -> 6 -> 0 -> trim, over 1..4.5 s) and a small
# roll-rate doublet (+15 then -15 deg/s about the velocity vector, 5.5..9 s;
# bank up to about 21 deg and back to wings level), sideslip held at 0.
# The design point is the flight condition, so the PID's gains, divided by the
# design's control effectiveness (B), are those of this condition.  Fly it with
#   nfc run scenarios/pid_doublet.yaml --out results/pid \
#       --controller examples.pid_controller:PidController
name: pid-doublet
description: >-
  Alpha doublet (6 deg, then 0 deg, 1-4.5 s) and a 15 deg/s roll-rate doublet
  (5.5-9 s) from the 152.4 m/s, 1000 m trim, sideslip held at 0.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 12
commands:
  alpha_deg: {interp: smooth, points: [[1, trim], [1.5, 6], [2.5, 6], [3, 0], [4, 0], [4.5, trim]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5.5, 0], [6, 15], [7, 15], [7.5, -15], [8.5, -15], [9, 0]]}
controller:
  design: {vt_mps: 152.4, alt_m: 1000}
