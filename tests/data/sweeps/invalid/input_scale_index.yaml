name: bad
base: ../base.yaml
controllers: [p]
parameters:
  input_scale[6]: {values: [2]}  # <- error
