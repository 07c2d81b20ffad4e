# @package _global_
# stage1_sac_lidar_rate_nstep3 with every learning rate annealed on a cosine from 3e-4 at the first update to
# 3e-5 at 150k frames (train.lr_schedule; in neither the thesis nor the published code): at a constant rate the
# last checkpoints of one run fail mostly different episodes (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3

train:
  lr_schedule: cosine
  lr_final_fraction: 0.1
