name: bad  # <- error
controllers: [p]
parameters:
  initial.vt_mps: {values: [150]}
