# Envelope rolls in disturbed air for tuning (issue 10): the ranges and disturbances of
# envelope_disturbed.yaml drawn with another seed. Settings may be chosen on this file;
# envelope_disturbed.yaml stays report-only.
name: envelope-disturbed-tuning
description: >-
  Start 100-200 m/s and 500-6000 m; alpha 10-30 deg; roll rate 20-60 deg/s;
  roll angle 90-360 deg; full or trim throttle; smooth or sharp commands; Dryden
  turbulence of severity 1-4 with 2-15 m/s wind at 20 ft; a 2-8 m/s lateral gust
  (1 s ramp, 1 s hold) at 5-10 s.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
faults:
  - {type: turbulence, severity: 3, wind_20ft_mps: 10, seed: 1}
  - {type: gust, magnitude_mps: 5, direction: [0, 1, 0], ramp_s: 1, hold_s: 1, time_s: 6}
sampling: {random: {samples: 60, seed: 18341}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
  faults[0].severity: {values: [1, 2, 3, 4]}
  faults[0].wind_20ft_mps: {range: [2, 15]}
  faults[0].seed: {values: [11, 12, 13, 14, 15, 16, 17, 18]}   # not the report-only file's
  faults[1].magnitude_mps: {range: [2, 8]}
  faults[1].time_s: {range: [5, 10]}
success: {unstable: false}
