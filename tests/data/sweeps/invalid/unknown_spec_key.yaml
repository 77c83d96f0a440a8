name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.vt_mps:
    value: [150]  # <- error
