# Case 2 of section 2.5 over the envelope (issue 32): B = B0 (I + dB) from the start, the
# elevator's and aileron's diagonal entries of dB in -30..+30 %, on rolls drawn over the
# envelope suite's ranges.  Fresh cases are drawn from it with `nfc draw` / `--draw`.
name: envelope-mixing
description: >-
  Envelope rolls (100-200 m/s, 500-6000 m, alpha 10-30 deg, 20-60 deg/s, 90-360 deg,
  full or trim throttle, smooth or sharp) with control mixing B0 (I + dB), dB[0][0] and
  dB[1][1] in [-0.3, 0.3].
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
faults:
  - {type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
sampling: {random: {samples: 40, seed: 3202}}
parameters:
  initial.vt_mps: {range: [100, 200]}
  initial.alt_m: {range: [500, 6000]}
  maneuver.alpha_deg: {range: [10, 30]}
  maneuver.mu_dot_dps: {range: [20, 60]}
  maneuver.roll_deg: {range: [90, 360]}
  maneuver.throttle: {values: [full, trim]}
  maneuver.shape: {values: [smooth, sharp]}
  faults[0].delta_b[0][0]: {range: [-0.3, 0.3]}
  faults[0].delta_b[1][1]: {range: [-0.3, 0.3]}
success: {unstable: false, beta_max_abs_deg: 1.0}
