name: bad
base: ../base.yaml
controllers: [p]
parameter:  # <- error
  initial.vt_mps: {values: [150]}
