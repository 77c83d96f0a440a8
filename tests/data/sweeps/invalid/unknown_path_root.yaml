name: bad
base: ../base.yaml
controllers: [p]
parameters:
  wind.speed_mps: {values: [1]}  # <- error
