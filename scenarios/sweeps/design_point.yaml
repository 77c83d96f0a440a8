# Issue 10's diagnosis of max |beta|: the design point of K_p (and of B_0, P) on the
# paper's roll.  The paper designs at 70 m/s, 1000 m (trim alpha 15.6 deg); slower trims
# design at the high alpha the roll is flown at (60 m/s: 22.0 deg, 55: 26.2, 50: 30.4).
name: design-point
description: >-
  The paper's roll with K_p, B_0 and P designed at 50, 55, 60, 70 (the paper) and
  100 m/s, 1000 m; P and the GRBFN.
base: ../stability_axis_roll.yaml
controllers: [p, grbf]
parameters:
  design.vt_mps: {values: [50, 55, 60, 70, 100]}
  inner.speed_ratio: {values: [1]}   # the GRBFN on the same K_p as P (its own inner loop off)
  inner.roll_rate_limit_dps: {values: [0]}   # and on P's command (no roll-rate limit)
success: {unstable: false, beta_max_abs_deg: 1.0}
