# A short parametric roll for the CI suite test (tests/campaign/test_suite.py).
name: short-envelope-roll
aircraft: f16_tp1538
initial: {vt_mps: 150, alt_m: 1000}
maneuver: {alpha_deg: 20, mu_dot_dps: 40, roll_deg: 80, pull_s: 2, hold_s: 1, recover_s: 2,
           settle_s: 2}
