# Entry config of evaluate.py: generalisation suites of the thesis §3.5 on a trained checkpoint.
#   python evaluate.py suite=zero_shot checkpoint=<checkpoint file or run folder>
defaults:
  - suite: zero_shot
  - logger: none
  - _self_

# a checkpoint file, or a run folder (its newest good checkpoint is used)
checkpoint: null
# episodes per configuration; null = the suite's default (zero-shot 100, warm-up 100, stress sweep 50)
episodes: null
# thesis base seed; per-configuration seeds are derived from it, disjoint from training seeds
# (nrnh_torchrl/evaluation/suites.py, configuration_seed)
seed: 99
# processes evaluating configurations at once; auto = os.cpu_count()
workers: auto
# envs each worker steps in lockstep with one batched policy call (nrnh_torchrl/evaluation/batched.py); every
# episode has its own reset seed, so results do not depend on this or on workers
envs_per_worker: 8
# run only these configuration ids (null = all of the suite), e.g. only=[ZS-A1,ZS-A2]
only: null
# env params written into every configuration after the suite's own, e.g. env_params={max_steps:600}
env_params: null
# write per-step trajectories (positions, obstacles) for failure analysis and plots
trajectories: true
plots: true
# trajectory plots: up to this many episodes per configuration (one per outcome / failure kind first)
plot_episodes: 4
# top-view GIFs per configuration (picked like the trajectory plots); also python -m nrnh_torchrl.evaluation.animate
gif_episodes: 0
# how the evaluation policy picks its action (nrnh_torchrl/evaluation/critic_guided.py): kind mean = the actor's
# deterministic action; kind critic (SAC only, not in the thesis) = of the mean and candidates - 1 fixed
# perturbations loc + spread * scale * eps (eps drawn once from seed), the one with the highest min(Q1, Q2)
action_selection:
  kind: mean
  candidates: 16
  spread: 1.0
  seed: 0
# failure classifier thresholds (nrnh_torchrl/evaluation/failures.py)
failures:
  # a timeout is "freezing" when the final tail of the episode stays within this radius (m) of its centroid
  freeze_radius: 0.5
  # a timeout is "circling" when the final tail loops at least this many turns around its own centroid
  circle_turns: 2.0
  # fraction of the episode's steps forming the tail
  tail_fraction: 0.5

hydra:
  run:
    dir: outputs/eval/${now:%Y-%m-%d}/${now:%H-%M-%S}_${suite.name}
  sweep:
    dir: outputs/eval/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${suite.name}
  job:
    chdir: false
