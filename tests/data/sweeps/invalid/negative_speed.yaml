name: bad
base: ../base.yaml
controllers: [p]
parameters:
  faults[0].scale: {values: [0.5]}
  initial.vt_mps: {values: [150, -10]}  # <- error
