# The stability-axis roll of the envelope suite: the paper's maneuver as a
# parametric roll (nfc/config/maneuver.py), varied by the sweep files beside it.
name: envelope-roll
description: >-
  Level trim, pull to alpha, roll about the velocity vector by roll_deg at
  mu_dot_dps, hold alpha, recover; sideslip held at 0.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
maneuver: {type: stability_axis_roll, alpha_deg: 30, mu_dot_dps: 30, roll_deg: 180,
           shape: smooth, throttle: full}
