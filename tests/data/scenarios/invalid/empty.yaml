# invalid: only a comment, no scenario  # <- error
