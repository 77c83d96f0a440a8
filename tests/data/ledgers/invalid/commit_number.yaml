draws:
  - {suite: "s", seed: 3, samples: 2, date: "2026-12-21", commit: 1234567, purpose: "test"}  # <- error
