draws: {suite: "s", seed: 3}  # <- error
