# Validation data (issue 32): the spent halves of the split suites and two recorded
# validation draws each of the envelope rolls and the doublets.  Settings may be chosen
# on it (it is not a test set); `nfc evaluate evaluations/validation --out DIR`.
name: validation
description: >-
  The validation halves of the envelope, fault, dB, c172x and learning-rate-band suites,
  and the envelope and doublet draws of seeds 44683, 42661 (rolls), 45691 and 43669 (doublets).
controllers: [p, p_inner, p_sched, rbf, grbf, grbf_frozen, grbf_paper]
sets:
  - {suite: suites/envelope, half: validation}
  - {suite: suites/envelope, draw: 44683}
  - {suite: suites/envelope, draw: 42661}
  - {suite: suites/doublets_tuning, draw: 45691}
  - {suite: suites/doublets_tuning, draw: 43669}
  - {suite: suites/faults, half: validation}
  - {suite: suites/delta_b, half: validation}
  - {suite: suites/c172x, half: validation}
  - {suite: suites/learning_rate_band, half: validation}
