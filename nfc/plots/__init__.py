"""Figures drawn from written results: a run's time histories, the paper's figures, and a sweep's plots."""
