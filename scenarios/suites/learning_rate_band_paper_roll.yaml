# Issue 10: the default GRBFN on the paper's roll at 0.3x to 3x its learning rate.
name: learning-rate-band-paper-roll
description: >-
  The paper's roll (scenarios/stability_axis_roll.yaml) with the GRBFN's learning
  rate scaled by 0.3, 0.5, 1, 2 and 3 (grbf.learning_rate_scale).
base: ../stability_axis_roll.yaml
controllers: [grbf]
parameters:
  grbf.learning_rate_scale: {values: [0.3, 0.5, 1, 2, 3]}
success: {unstable: false, beta_max_abs_deg: 1.0}
