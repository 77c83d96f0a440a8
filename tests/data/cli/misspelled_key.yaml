# Invalid: 'duraton_s' is a misspelling of duration_s (line 6).
name: misspelled
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 1
duraton_s: 6
