# Second set of unseen envelope rolls (issue 10): 80 more draws over the envelope
# suite's ranges (envelope.yaml, a fourth seed), written before the seventh search
# (the GRBFN's inner loop at inner.speed_ratio 0.82) started, after the unseen rolls
# (envelope_unseen.yaml) had been flown once. That search scored worse on the tuning
# half than the sixth, so the sixth's settings stayed; these rolls were flown once,
# with them, to report. No setting was chosen on them and none may be.
name: envelope-unseen2
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s;
  roll angle 90-360 deg; full or trim throttle; smooth or sharp commands (new draws).
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 80, seed: 4049}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
success: {unstable: false, beta_max_abs_deg: 1.0}
