# Neither surfaces nor commands: fly the trimmed condition.
name: trimmed
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 2.5
