name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[0].scale: {values: [1, half]}  # <- error
