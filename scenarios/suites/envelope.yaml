# The flight-envelope suite (issue 10): 160 stability-axis rolls drawn over the
# envelope, split with a fixed seed into a tuning half and a validation half
# (nfc sweep ... --half tuning | validation). Settings are chosen on the tuning
# half only (nfc tune); the validation half is flown to report. Fresh test rolls
# over the same ranges are drawn with seeds of their own (nfc draw; draws.yaml).
name: envelope
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s;
  roll angle 90-360 deg; full or trim throttle; smooth or sharp commands.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 160, seed: 2026}}
split: {seed: 10}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
success: {unstable: false, beta_max_abs_deg: 1.0}
