# invalid: trim has no meaning for surface offsets
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  elevator_deg:
    interp: step
    points:
      - [0, 0]
      - [1, trim]  # <- error
