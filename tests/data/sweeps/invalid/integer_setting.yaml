name: bad
base: ../base.yaml
controllers: [grbf]
parameters:
  grbf.max_neurons: {values: [10.5]}  # <- error
