name: bad
base: ../base.yaml
controllers: [p]
parameters:
  design.Q: {values: [2]}  # <- error
