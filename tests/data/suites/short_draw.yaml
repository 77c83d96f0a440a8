# A random suite to draw from in tests of the ledger of draws (issue 32): two short rolls
# flown by P only, so that a drawn sweep flies in seconds.
name: short-draw
base: short_roll.yaml
controllers: [p]
sampling: {random: {samples: 2, seed: 6}}
parameters:
  initial.vt_mps: {range: [140, 160]}
  maneuver.alpha_deg: {range: [10, 20]}
success: {unstable: false}
