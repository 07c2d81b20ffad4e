# @package hydra.launcher
# Parallel sweeps on one machine through submitit's local executor: each job of the sweep runs in its own fresh
# Python process (clean torch threads, RNG and PyBullet clients; one crashing job does not take the others down),
# all jobs at once. Size the sweep to the machine: each job keeps about 2 cores busy (learner + simulator).
#   python train.py -m seed=1,2 hydra/launcher=local
# submitit's logs and pickles go to <sweep dir>/.submitit/<job id>.
defaults:
  - submitit_local
  - _self_

# a job still running after this is killed (resume it with `python train.py resume=<run dir>`)
timeout_min: 1440
cpus_per_task: 2
gpus_per_node: 0
tasks_per_node: 1
nodes: 1
