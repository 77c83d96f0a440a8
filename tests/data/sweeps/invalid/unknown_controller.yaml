name: bad
base: ../base.yaml
controllers:
  - p
  - lqr  # <- error
parameters:
  initial.vt_mps: {values: [150]}
