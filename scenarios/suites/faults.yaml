# The paper's robustness cases (section 2.5) in the envelope suite: Case 1,
# one surface's effectiveness from 100 % down to 30 % from the start of the
# roll (5 s), on the paper's roll; split like the envelope.
name: envelope-faults
description: >-
  Elevator, aileron or rudder effectiveness 100, 85, 70, 55, 40 or 30 % from 5 s,
  the paper's roll from 152.4 m/s, 1000 m.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
faults:
  - {type: effectiveness, surface: elevator, scale: 1.0, time_s: 5}
split: {seed: 11}
parameters:
  faults[0].surface: {values: [elevator, aileron, rudder]}
  faults[0].scale: {values: [1.0, 0.85, 0.7, 0.55, 0.4, 0.3]}
success: {unstable: false, beta_max_abs_deg: 1.0}
