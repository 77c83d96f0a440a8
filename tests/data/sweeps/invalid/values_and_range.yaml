name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.vt_mps: {values: [150], range: [130, 170], steps: 3}  # <- error
