name: bad
base: ../base.yaml
controllers: [p]
sampling: latin-hypercube  # <- error
parameters:
  initial.vt_mps: {values: [150]}
