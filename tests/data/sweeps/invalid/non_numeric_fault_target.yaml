name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[0].surface: {values: [1]}  # <- error
