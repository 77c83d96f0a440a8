name: random-test
base: base.yaml
controllers: [rbf]
sampling: {random: {samples: 20, seed: 8}}
parameters:
  faults[0].time_s: {range: [0.5, 2]}
  initial.vt_mps: {values: [140, 150, 160]}
