name: bad
base: ../no_such_scenario.yaml  # <- error
controllers: [p]
parameters:
  initial.vt_mps: {values: [150]}
