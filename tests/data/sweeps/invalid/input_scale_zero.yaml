name: bad
base: ../base.yaml
controllers: [p]
parameters:
  input_scale[0]: {values: [10, 0]}  # <- error
