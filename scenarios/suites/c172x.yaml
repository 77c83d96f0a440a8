# The second aircraft in the envelope suite: the stock c172x's coordinated
# rolls at other speeds and roll rates, with the same controller settings
# (only its design point); split like the envelope.
name: envelope-c172x
description: >-
  c172x coordinated +-30 deg banks from 45-60 m/s at 0.5-2 times the 10 deg/s
  roll rate.
base: ../c172x_coordinated_roll.yaml
controllers: [p, p_sched, p_inner, grbf, grbf_paper]
sampling: {random: {samples: 16, seed: 172}}
split: {seed: 13}
parameters:
  # eight start speeds, chosen when the trim failed at 46-48 and 52.5-54 m/s (JSBSim's
  # alpha-dot lagged one evaluation: Simulation._settle_rate_terms); kept, so that the
  # halves are the ones the settings were tuned on
  initial.vt_mps: {values: [45, 47, 49, 50, 51, 55, 57.5, 60]}
  commands.mu_dot_dps.scale: {range: [0.5, 2.0]}
success: {unstable: false}
