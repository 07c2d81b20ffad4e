# @package _global_
# The stage-1 result's faster-learning variant: actor and critics 128 x 128 with two updates per frame, the same
# learner cost per frame as 256 x 256 at one (README "SAC on curriculum stage 1"). Not the thesis's sizes.
defaults:
  - stage1_sac

algo:
  hidden_sizes: [128, 128]

train:
  utd_ratio: 2
