draws:
  - {suite: "s", seed: 1, samples: 2, date: "2026-12-21", commit: "abc1234", purpose: "test"}
  - {suite: "s", seed: 3, samples: 2, date: "2026-13-01", commit: "abc1234", purpose: "test"}  # <- error
