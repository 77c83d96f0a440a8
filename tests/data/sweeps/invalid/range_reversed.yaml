name: bad
base: ../base.yaml
controllers: [p]
parameters:
  initial.vt_mps:
    range: [170, 130]  # <- error
    steps: 3
