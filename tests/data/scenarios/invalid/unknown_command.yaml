# invalid: not a command channel
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
commands:
  theta_deg: 5  # <- error
