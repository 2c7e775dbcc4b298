"""Offline analyses of rollouts on the batched core: ``python -m evaluation.analysis.NAME``."""
