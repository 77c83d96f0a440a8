# invalid: two points at the same time
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
commands:
  mu_dot_dps:
    interp: smooth
    points:
      - [0, 0]
      - [2, 30]
      - [2, 0]  # <- error
