# Open-loop elevator and aileron doublets about the 152.4 m/s, 1000 m trim.
# The offsets are added to the trim deflections (deg; positive elevator is
# trailing edge down, i.e. nose down): an elevator doublet -2/+2 deg over
# 1..2 s excites the short period, then an aileron pulse of 5 deg over
# 3..3.5 s excites roll and the Dutch roll.  Fly it with
#   nfc run scenarios/doublet.yaml --out out/doublet --plots
name: elevator-doublet
description: >-
  Open-loop elevator doublet (1-2 s) and aileron pulse (3-3.5 s) from the
  152.4 m/s, 1000 m trim.
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
surfaces:
  elevator_deg: {interp: step, points: [[0, 0], [1, -2], [1.5, 2], [2, 0]]}
  aileron_deg: {interp: step, points: [[0, 0], [3, 5], [3.5, 0]]}
