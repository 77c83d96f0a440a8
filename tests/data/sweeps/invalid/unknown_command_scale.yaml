name: bad
base: ../base.yaml
controllers: [p]
parameters:
  commands.throttle.scale: {values: [2]}  # <- error
