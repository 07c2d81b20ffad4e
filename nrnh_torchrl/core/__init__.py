"""The shared core: env wrapping, the off-policy and tabular training loops, the learner, replay and n-step
returns, checkpoints, run folders and logging, config checks, registries, errors and seeding."""
