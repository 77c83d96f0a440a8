# More tuning rolls (issue 10): 240 draws over the envelope suite's ranges
# (envelope.yaml, an eighth seed), to choose settings on beside the tuning half. The
# failures left after the tenth search are rare (1-2 in 100 rolls), too rare for the
# tuning half's 80 rolls to hold one; settings may be chosen on these rolls, and so
# they are never reported as held-out.
name: envelope-tuning2
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s;
  roll angle 90-360 deg; full or trim throttle; smooth or sharp commands (new draws).
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 240, seed: 8111}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
success: {unstable: false, beta_max_abs_deg: 1.0}
