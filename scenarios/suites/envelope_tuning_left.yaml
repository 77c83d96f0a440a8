# Left tuning rolls (issue 10): 120 draws over the envelope suite's ranges rolled to the
# left (maneuver.direction left, a seed of their own).  Every tuning set before rolled to
# the right, and the left rolls of envelope_left.yaml, which are only reported, beat P
# less often than their mirror images; settings may be chosen on these rolls, so they
# are never reported as held-out.  Committed before anything was flown on them.
name: envelope-tuning-left
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s to the
  left; roll angle 90-360 deg; full or trim throttle; smooth or sharp commands.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 120, seed: 40637}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
  maneuver.direction: {values: [left]}
success: {unstable: false, beta_max_abs_deg: 1.0}
