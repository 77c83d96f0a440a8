# Doublets to choose settings on (issue 10): the rolls of the envelope suite have
# no fast alpha reversal, and the PID example's doublet (pid_doublet.yaml) showed
# the GRBFN's weakness there. 120 draws (a seed of their own); settings may be
# chosen on them, so they are never reported as validation: the draws of their
# ranges recorded in draws.yaml are (nfc sweep suites/doublets_tuning --draw SEED).
# The design point is drawn too (the envelope rolls are all designed at 70 m/s).
name: doublets-tuning
description: >-
  Start 100-200 m/s and 500-6000 m; alpha doublet to 4-16 deg then -2-4 deg;
  roll-rate doublet of 10-60 deg/s; ramps 0.3-1 s, holds 0.5-2 s; full or trim
  throttle; smooth or sharp commands; design point 70-160 m/s.
base: envelope_doublet.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 120, seed: 11173}}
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
