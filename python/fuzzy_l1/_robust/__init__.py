"""Robustness studies: uncertainty over scenarios, Monte Carlo evaluation, its result."""
