# invalid: aircraft given twice
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
aircraft: f16  # <- error
duration_s: 6
