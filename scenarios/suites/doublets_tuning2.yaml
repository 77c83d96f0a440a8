# More doublets to choose settings on (issue 10): the ranges of doublets_tuning.yaml,
# 240 new draws (a seed of their own). doublets_tuning.yaml's 120 had one failure of
# the GRBFN where the held-out sets had 0-6 each, and did not see the departures a
# doubled LQR weight on beta added there (docs/decisions.md, "The β weight faded with speed"). Settings may be
# chosen on them, so they are never reported as held-out.
name: doublets-tuning2
description: >-
  Start 100-200 m/s and 500-6000 m; alpha doublet to 4-16 deg then -2-4 deg;
  roll-rate doublet of 10-60 deg/s; ramps 0.3-1 s, holds 0.5-2 s; full or trim
  throttle; smooth or sharp commands; design point 70-160 m/s (new draws).
base: envelope_doublet.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 240, seed: 41651}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_high_deg: {range: [4, 16]}
  maneuver.alpha_low_deg: {range: [-2, 4]}
  maneuver.mu_dot_dps: {range: [10, 60]}
  maneuver.ramp_s: {range: [0.3, 1.0]}
  maneuver.hold_s: {range: [0.5, 2.0]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
  design.vt_mps: {values: [70, 100, 130, 160]}
success: {unstable: false, beta_max_abs_deg: 1.0}
