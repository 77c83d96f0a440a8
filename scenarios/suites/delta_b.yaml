# Case 2 of section 2.5 in the envelope suite: B = B0 (I + dB) from the start,
# the elevator and aileron diagonal entries of dB at -30, 0 and +30 %; split
# like the envelope.
name: envelope-delta-b
description: >-
  Control mixing B0 (I + dB), dB[0][0] and dB[1][1] in {-0.3, 0, 0.3}, the
  paper's roll from 152.4 m/s, 1000 m.
base: envelope_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
faults:
  - {type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}
split: {seed: 12}
parameters:
  faults[0].delta_b[0][0]: {values: [-0.3, 0, 0.3]}
  faults[0].delta_b[1][1]: {values: [-0.3, 0, 0.3]}
success: {unstable: false, beta_max_abs_deg: 1.0}
