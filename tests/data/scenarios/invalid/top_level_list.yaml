# invalid: the top level is a list
- name: doublet  # <- error
  aircraft: f16_tp1538
