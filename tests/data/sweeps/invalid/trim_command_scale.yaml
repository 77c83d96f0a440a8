name: bad
base: ../base.yaml
controllers: [p]
parameters:
  commands.beta_deg.scale: {values: [2]}  # <- error
