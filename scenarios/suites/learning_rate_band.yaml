# Issue 10: the default GRBFN's stability over a wide band of learning rates, 0.3x to
# 3x the default (nfc/control/settings.py), on envelope rolls drawn like envelope.yaml
# (a scale of the learning rate drawn per roll, so the band follows whatever eta is,
# the default or a candidate of nfc tune's); split like the envelope, and the validation
# half is the one reported.
name: learning-rate-band
description: >-
  The GRBFN with its learning rate scaled by 0.3, 0.5, 1, 2 and 3 (of whatever
  it is set to: grbf.learning_rate_scale) on 100 envelope rolls.
base: envelope_roll.yaml
controllers: [grbf]
sampling: {random: {samples: 100, seed: 2028}}
split: {seed: 16}
parameters:
  grbf.learning_rate_scale: {values: [0.3, 0.5, 1, 2, 3]}
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
success: {unstable: false}
