# invalid: a value that is text
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
commands:
  alpha_deg:
    interp: smooth
    points:
      - [0, trim]
      - [3, thirty]  # <- error
