# invalid: vt_mps must be > 0
name: doublet
aircraft: f16_tp1538
initial:
  vt_mps: 0  # <- error
  alt_m: 1000
duration_s: 6
