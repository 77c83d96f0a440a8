draws:
  - {suite: "s", seed: 1.5, samples: 2, date: "2026-12-21", commit: "abc1234", purpose: "test"}  # <- error
