name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.gamma_deg: {values: [1]}  # <- error
