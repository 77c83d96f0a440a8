draws:
  - {suite: "s", seed: 1, samples: 2, date: "2026-12-21", commit: "abc1234", purpose: "test"}
  - {suite: "t", seed: 2, samples: 2, date: "2026-12-21", commit: "abc1234", purpose: "test"}
  - {suite: "u", seed: 1, samples: 2, date: "2026-12-21", commit: "abc1234", purpose: "test"}  # <- error
