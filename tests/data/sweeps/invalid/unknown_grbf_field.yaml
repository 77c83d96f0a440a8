name: bad
base: ../base.yaml
controllers: [grbf]
parameters:
  grbf.learning_rates: {values: [0.01]}  # <- error
