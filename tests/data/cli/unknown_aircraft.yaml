# Invalid: there is no aircraft profile 'f22_raptor' (line 3).
name: unknown-aircraft
aircraft: f22_raptor
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 1
