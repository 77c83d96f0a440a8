# invalid: unknown key in initial
name: doublet
aircraft: f16_tp1538
initial:
  vt_mps: 152.4
  alt_m: 1000
  gamma_deg: 3  # <- error
duration_s: 6
