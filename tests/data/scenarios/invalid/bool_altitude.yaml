# invalid: a YAML boolean is not a number
name: doublet
aircraft: f16_tp1538
initial:
  vt_mps: 152.4
  alt_m: true  # <- error (YAML 1.2: yes and on are text, true is a boolean)
duration_s: 6
