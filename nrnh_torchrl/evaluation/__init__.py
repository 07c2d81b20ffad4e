"""Evaluation: deterministic rollouts, outcome metrics with Wilson intervals."""
