name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.vt_mps: {values: [150]}
success:
  beta_rms_deg: 1  # <- error
