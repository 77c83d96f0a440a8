name: bad
base: ../base.yaml
controllers:
  - none  # <- error
parameters:
  initial.vt_mps: {values: [150]}
