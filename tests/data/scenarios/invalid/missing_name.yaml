# invalid: no name
aircraft: f16_tp1538  # <- error (the scenario mapping starts here)
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
