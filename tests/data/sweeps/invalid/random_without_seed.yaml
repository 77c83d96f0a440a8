name: bad
base: ../base.yaml
controllers: [p]
sampling:
  random: {samples: 4}  # <- error
parameters:
  initial.vt_mps: {values: [150]}
