# Open loop past the aerodynamic data: from the 100 m/s, 1000 m trim the
# elevator is pulled 25 deg trailing edge up (full nose up) at 0.5 s and held.
# The nose pitches up until alpha leaves the data's range (> 90 deg) near
# t = 3 s; the run must stop there and be written as incomplete.
name: alpha-departure
aircraft: f16_tp1538
initial: {vt_mps: 100, alt_m: 1000}
duration_s: 10
surfaces:
  elevator_deg: {interp: step, points: [[0, 0], [0.5, -25]]}
