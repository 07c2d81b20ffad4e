"""Evaluation: deterministic rollouts and Wilson-interval metrics, the generalisation suites of ``evaluate.py``
(suites, policy_io, parallel, finetune, report, plots), failure analysis (trajectories, failures, animate) and
aggregation of multiruns over seeds (aggregate, stats)."""
