# Four samples of the short maneuver, flown by two controllers (8 runs):
# 40 m/s cannot be trimmed (error rows), an elevator stuck at 25 deg from
# 0.5 s departs (incomplete rows); at 10 s the fault comes after the end.
name: tiny
base: base.yaml
controllers: [p, grbf]
faults:
  - {type: stuck, surface: elevator, position_deg: 25, time_s: 10}
parameters:
  initial.vt_mps: {values: [150, 40]}
  faults[1].time_s: {values: [10, 0.5]}
