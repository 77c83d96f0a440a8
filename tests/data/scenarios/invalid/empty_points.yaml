# invalid: a profile needs at least one point
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
commands:
  alpha_deg:
    interp: linear
    points: []  # <- error
