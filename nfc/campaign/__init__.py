"""Flying things and what comes of it: runs, metrics, comparisons, sweeps, evaluations, the reproduction, benchmarks and tuning."""
