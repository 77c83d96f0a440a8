# invalid: initial is a number
name: doublet
aircraft: f16_tp1538
initial: 152.4  # <- error
duration_s: 6
