# Robustness case 1 of the paper (section 2.5), elevator: B = k B0 for the
# elevator column, k from 1.0 (nominal) down to 0.3, from t = 5 s (as the roll
# starts), on the high-alpha stability-axis roll flown from three speeds.
name: elevator-effectiveness
description: >-
  Elevator loss of effectiveness from 5 s, 100 % down to 30 %, at 140, 152.4
  and 165 m/s; P, gain-scheduled P, RBFN, GRBFN and the paper's rule.
base: ../stability_axis_roll.yaml
controllers: [p, p_sched, p_inner, rbf, grbf, grbf_paper]
faults:
  - {type: effectiveness, surface: elevator, scale: 1.0, time_s: 5}
parameters:
  faults[0].scale: {values: [1.0, 0.85, 0.7, 0.55, 0.4, 0.3]}
  initial.vt_mps: {values: [140, 152.4, 165]}
success:            # the paper's GRBFN statements: sideslip within 1 deg, alpha tracked
  beta_max_abs_deg: 1.0
  alpha_rms_err_deg: 2.0
