# Issue 10: the default GRBFN on the paper's roll at 0.3x to 3x its learning rate.
name: learning-rate-band-paper-roll
description: >-
  The paper's roll (scenarios/stability_axis_roll.yaml) with the GRBFN's learning
  rate at 0.3, 0.5, 1, 2 and 3 times the default 0.093.
base: ../stability_axis_roll.yaml
controllers: [grbf]
parameters:
  grbf.learning_rate: {values: [0.0279, 0.0465, 0.093, 0.186, 0.279]}
success: {unstable: false, beta_max_abs_deg: 1.0}
