name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[01].scale: {values: [1]}  # <- error
