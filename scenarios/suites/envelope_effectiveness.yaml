# Case 1 of section 2.5 over the envelope (issue 32): one surface's effectiveness cut to
# 30-100 % as the roll starts (5 s), on rolls drawn over the envelope suite's ranges.
# Fresh fault cases are drawn from it with `nfc draw` / `--draw`; its own sampling is
# only a default for a plain `nfc sweep`.
name: envelope-effectiveness
description: >-
  Envelope rolls (100-200 m/s, 500-6000 m, alpha 10-30 deg, 20-60 deg/s, 90-360 deg,
  full or trim throttle, smooth or sharp) with the elevator's, aileron's or rudder's
  effectiveness at 30-100 % from 5 s.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
faults:
  - {type: effectiveness, surface: elevator, scale: 1.0, time_s: 5}
sampling: {random: {samples: 40, seed: 3201}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
  faults[0].surface: {values: [elevator, aileron, rudder]}
  faults[0].scale: {range: [0.3, 1.0]}
success: {unstable: false, beta_max_abs_deg: 1.0}
