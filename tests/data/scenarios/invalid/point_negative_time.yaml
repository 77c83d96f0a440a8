# invalid: times start at 0 or later
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  aileron_deg:
    interp: step
    points:
      - [-1, 0]  # <- error
      - [1, 5]
