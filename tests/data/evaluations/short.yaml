# A small evaluation for the tests (issue 32): the short suite's validation half, flown by
# the GRBFN, its inner loop alone and itself with learning frozen.
name: short
controllers: [p_inner, grbf, grbf_frozen]
sets:
  - {suite: ../suites/short_suite.yaml, half: validation}
