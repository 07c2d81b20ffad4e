"""Evaluation as a library: batched deterministic rollouts, Wilson-interval metrics and statistics, the
generalisation suites of ``evaluate.py`` (suites, policy_io, parallel, report, plots), failure analysis
(trajectories, failures, animate), paired comparisons and aggregation of multiruns over seeds.

It reads checkpoints and envs and never imports a training loop; the warm-up suite's fine-tuning is handed in
by ``evaluate.py`` (:func:`nrnh_torchrl.jobs.evaluate`).
"""
