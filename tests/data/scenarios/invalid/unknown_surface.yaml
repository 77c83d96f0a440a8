# invalid: not a surface channel
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  elevator_deg: 1
  flap_deg: 5  # <- error
