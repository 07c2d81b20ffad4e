"""Experiment jobs that need more than one training run (selected by ``job:`` in an experiment preset)."""
