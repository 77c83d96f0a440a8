# invalid: alt_m must be >= 0
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4,
          alt_m: -5}  # <- error
duration_s: 6
