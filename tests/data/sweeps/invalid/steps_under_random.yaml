name: bad
base: ../base.yaml
controllers: [p]
sampling: {random: {samples: 3, seed: 1}}
parameters:
  initial.vt_mps: {range: [130, 170], steps: 3}  # <- error
