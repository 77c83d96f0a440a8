# The doublet of the envelope suite: a fast alpha reversal, then a roll-rate
# reversal (maneuver type doublet, nfc/config/maneuver.py; its defaults are
# pid_doublet.yaml's commands), varied by the doublet sweep files beside it.
# 8 s after the roll-rate doublet: the 3 s settling time and the 4 s final window of
# nfc/campaign/metrics.py then both follow the last command change.
name: envelope-doublet
description: >-
  Level trim; alpha to alpha_high_deg, to alpha_low_deg and back to trim; then
  mu_dot to +mu_dot_dps, to -mu_dot_dps and back to 0; sideslip held at 0.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
maneuver: {type: doublet, settle_s: 8}
