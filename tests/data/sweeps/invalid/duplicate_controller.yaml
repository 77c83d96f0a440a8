name: bad
base: ../base.yaml
controllers:
  - p
  - p  # <- error
parameters:
  initial.vt_mps: {values: [150]}
