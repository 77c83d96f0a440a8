# invalid: duration with a unit in the value
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6 s  # <- error
