# invalid: a YAML boolean is not a number
name: doublet
aircraft: f16_tp1538
initial:
  vt_mps: 152.4
  alt_m: yes  # <- error
duration_s: 6
