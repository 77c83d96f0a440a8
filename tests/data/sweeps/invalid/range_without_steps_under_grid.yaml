name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.vt_mps: {range: [130, 170]}  # <- error
