# Robustness case 2 of the paper (section 2.5): the control matrix off by a
# multiplicative error, B = B0 (I + dB), present from the start (the aircraft
# is trimmed with it); the controller keeps the nominal B0 and P.  The
# elevator and aileron diagonal entries of dB are swept over [-0.3, 0.3].
name: delta-b
description: >-
  B = B0 (I + dB) from t = 0 with dB = diag(d_e, d_a, 0), d_e and d_a each
  -0.3, 0, 0.3; P, RBFN and GRBFN on the stability-axis roll.
base: ../stability_axis_roll.yaml
controllers: [p, p_sched, p_inner, rbf, grbf, grbf_paper]
faults:
  - {type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]], time_s: 0}
parameters:
  faults[0].delta_b[0][0]: {range: [-0.3, 0.3], steps: 3}
  faults[0].delta_b[1][1]: {range: [-0.3, 0.3], steps: 3}
success:
  beta_max_abs_deg: 1.0
  alpha_rms_err_deg: 2.0
