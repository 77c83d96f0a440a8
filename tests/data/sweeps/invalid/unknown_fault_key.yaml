name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[0].lag_radps: {values: [5]}  # <- error
