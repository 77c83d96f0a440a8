# Extra tuning rolls for the shortened suite (nfc tune --more): 2 rolls, unsplit.
name: short-more
base: short_roll.yaml
controllers: [p, grbf]
sampling: {random: {samples: 2, seed: 5}}
parameters:
  initial.vt_mps: {range: [120, 180]}
  maneuver.alpha_deg: {range: [10, 25]}
success: {unstable: false}
