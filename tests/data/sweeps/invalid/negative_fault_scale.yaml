name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[0].scale: {range: [-0.5, 1], steps: 4}  # <- error
