# Issue 10: the GRBFN limit-cycles after a fast roll at low speed and high alpha.
# The paper's stability-axis roll (scenarios/stability_axis_roll.yaml) from
# 130 m/s, 1500 m: alpha to 25 deg by 3 s and held; from 5 s roll at 40 deg/s
# (1 s rise, 3.5 s hold, 1 s arrest).  After the roll the GRBFN's aileron
# command swings far past its +-20 deg stops to the end; P alone settles.
# With the physical actuators and converged integration (issue 9) the rule and
# settings shipped before issue 10 (no normalisation, no leakage, no command
# limiting; eta 0.015, centre and width gains 0.01, growth gain 0.4) stay
# stable here up to eta 0.03; at 0.06 the adaptation limit-cycles with the
# aileron command on its stops: that is the run the metrics must flag.
# (On the inner loop of the design point, as the rule was flown then.)
name: issue10-slow-high-alpha-roll
aircraft: f16_tp1538
initial: {vt_mps: 130, alt_m: 1500}
duration_s: 20
throttle: {interp: linear, points: [[0, trim], [1, 1]]}   # full power
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [3, 25]]}
  beta_deg: 0
  mu_dot_dps: {interp: smooth, points: [[5, 0], [6, 40], [9.5, 40], [10.5, 0]]}
controller:
  inner: {speed_ratio: 1}   # the design point's K_p, as before issue 10
  grbf: {learning_rate: 0.06, saturation: ignore, center_gain: 0.01, width_gain: 0.01,
         growth_gain: 0.4, distance_threshold: 0.3, weight_bound: 10, error_threshold: 2.0,
         max_neurons: 50}
