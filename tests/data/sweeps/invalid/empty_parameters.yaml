name: bad
base: ../base.yaml
controllers: [p]
parameters: {}  # <- error
