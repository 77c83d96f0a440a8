# invalid: not YAML
name: doublet
aircraft: f16_tp1538: extra  # <- error
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
