# invalid: a point with three numbers
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  elevator_deg:
    interp: step
    points:
      - [0, 0]
      - [1, 2, 3]  # <- error
