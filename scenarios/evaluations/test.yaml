# The test set of issue 32, drawn once after the defaults were frozen (the ledger's
# seeds 320201-320204, recorded before any of it was flown) and flown once:
# `nfc evaluate evaluations/test --out DIR`.  It is never used to choose anything.
name: test
description: >-
  Fresh draws over the envelope suite's rolls (200), the doublets' ranges (100) and the
  paper's two fault cases over the envelope (40 effectiveness cuts to 30-100 %, 40 dB
  mixings of -30..30 %).
controllers: [p, p_inner, p_sched, rbf, grbf, grbf_frozen, grbf_paper]
sets:
  - {suite: suites/envelope, draw: 320201}
  - {suite: suites/doublets_tuning, draw: 320202}
  - {suite: suites/envelope_effectiveness, draw: 320203}
  - {suite: suites/envelope_mixing, draw: 320204}
