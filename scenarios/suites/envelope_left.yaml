# Left rolls over the envelope suite's ranges (issue 10): every other suite file rolls to
# the right, so these 120 mirrored draws (maneuver.direction left, a seed of their own)
# are a maneuver no setting was chosen on.  Committed after the twenty-third search's
# defaults shipped and flown once with them; flown only to report, no setting may be
# chosen on it.
name: envelope-left
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s to the
  left; roll angle 90-360 deg; full or trim throttle; smooth or sharp commands.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 120, seed: 35593}}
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
