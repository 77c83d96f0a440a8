# The paper's roll (scenarios/stability_axis_roll.yaml) in the envelope suite, from
# three start speeds; split like the envelope.
name: envelope-paper-roll
description: >-
  The paper's high-alpha stability-axis roll from 140, 152.4 and 165 m/s, 1000 m.
base: ../stability_axis_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
split: {seed: 15}
parameters:
  initial.vt_mps: {values: [140, 152.4, 165]}
success: {unstable: false, beta_max_abs_deg: 1.0}
