# A shortened envelope suite for CI: 6 rolls drawn like scenarios/suites/envelope.yaml,
# split into halves of 3.
name: short-suite
base: short_roll.yaml
controllers: [p, grbf]
sampling: {random: {samples: 6, seed: 3}}
split: {seed: 4}
parameters:
  initial.vt_mps: {range: [120, 180]}
  maneuver.alpha_deg: {range: [10, 25]}
  maneuver.shape: {values: [smooth, sharp]}
  maneuver.throttle: {values: [full, trim]}
success: {unstable: false}
