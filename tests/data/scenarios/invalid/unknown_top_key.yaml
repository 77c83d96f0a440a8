# invalid: misspelled top-level key
name: doublet
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
durations_s: 6  # <- error
