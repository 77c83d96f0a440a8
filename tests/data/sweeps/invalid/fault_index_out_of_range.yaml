name: bad
base: ../base.yaml
controllers: [p]
faults:
  - {type: wind, north_mps: 5}
parameters:
  faults[2].north_mps: {values: [1]}  # <- error
