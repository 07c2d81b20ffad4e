# @package _global_
# stage1_sac_lidar_rate with 3-step returns in the replay (algo.n_step; in neither the thesis nor the published
# code): the reward of reaching round a box reaches the first step of the detour sooner (README "SAC on
# curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate

algo:
  n_step: 3
