"""Reading and writing files: strict YAML, its schemas, whole-or-nothing output, and text bound for a terminal."""
