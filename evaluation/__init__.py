"""Evaluation: the paper's 729-episode protocol, in-process (batched) and through LCM."""
