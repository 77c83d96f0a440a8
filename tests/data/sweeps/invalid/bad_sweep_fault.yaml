name: bad
base: ../base.yaml
controllers: [p]
faults:
  - {type: effectiveness, surface: flap, scale: 0.5}  # <- error
parameters:
  faults[1].scale: {values: [0.5]}
