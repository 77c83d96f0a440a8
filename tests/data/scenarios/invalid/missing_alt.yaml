# invalid: initial without alt_m
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4}  # <- error
duration_s: 6
