name: bad
base: ../base.yaml
controllers: [p]
sampling:
  random:
    samples: 0  # <- error
    seed: 1
parameters:
  initial.vt_mps: {values: [150]}
