name: grid-test
description: every kind of parameter, grid sampling
base: base.yaml
controllers: [p, grbf]
faults:
  - {type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
parameters:
  faults[0].scale: {values: [1.0, 0.5]}
  faults[1].delta_b[1][1]: {range: [-0.3, 0.3], steps: 3}
  commands.alpha_deg.scale: {values: [0.8]}
  initial.psi_deg: {values: [90]}
  grbf.learning_rate: {values: [0.01]}
  grbf.max_neurons: {values: [20]}
  input_scale[2]: {values: [45]}
success:
  beta_max_abs_deg: 0.5
  alpha_rms_err_deg: 2
