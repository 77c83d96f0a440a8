# Twenty-first set of unseen envelope rolls (issue 10): 120 more draws over the envelope
# suite's ranges (envelope.yaml, a twenty-fourth seed), committed after the twentieth
# set had been flown once (with the LQR weight on beta faded with speed), before anything
# was flown on it. It is flown only to report settings shipped after that. No setting is
# chosen on it and none may be.
name: envelope-unseen21
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s;
  roll angle 90-360 deg; full or trim throttle; smooth or sharp commands (new draws).
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 120, seed: 44683}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
success: {unstable: false, beta_max_abs_deg: 1.0}
