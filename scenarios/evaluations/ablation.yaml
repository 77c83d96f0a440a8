# The ablation set of issue 32 (validation data, part of evaluations/validation): the
# envelope suite's validation rolls, one doublet draw and the fault and dB validation
# halves, small enough that each option of the default can be flown switched off;
# `python scripts/ablation.py --evaluation evaluations/ablation --out DIR/ablation.md`.
name: ablation
description: >-
  The envelope, fault and dB validation halves and the doublet draw of seed 43669.
controllers: [p_inner, grbf]
sets:
  - {suite: suites/envelope, half: validation}
  - {suite: suites/doublets_tuning, draw: 43669}
  - {suite: suites/faults, half: validation}
  - {suite: suites/delta_b, half: validation}
