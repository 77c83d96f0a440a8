name: bad
base: ../base.yaml
controllers: [p]
faults:
  - {type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
parameters:
  faults[1].delta_b[3][0]: {values: [0.1]}  # <- error
