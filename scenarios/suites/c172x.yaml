# The second aircraft in the envelope suite: the stock c172x's coordinated
# rolls at other speeds and roll rates, with the same controller settings
# (only its design point); split like the envelope.
name: envelope-c172x
description: >-
  c172x coordinated +-30 deg banks from 45-60 m/s at 0.5-2 times the 10 deg/s
  roll rate.
base: ../c172x_coordinated_roll.yaml
controllers: [p, p_sched, grbf, grbf_paper]
sampling: {random: {samples: 16, seed: 172}}
split: {seed: 13}
parameters:
  initial.vt_mps: {range: [45, 60]}
  commands.mu_dot_dps.scale: {range: [0.5, 2.0]}
success: {unstable: false}
