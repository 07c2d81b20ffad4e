# @package _global_
# stage1_sac_utd2 with each lidar ray's range rate (m/s, clipped at 5) beside the ranges: a single scan cannot
# tell a moving cylinder coming at the robot from one moving away (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_utd2

env:
  params:
    observation: [lidar, lidar_rate, goal_rel, velocity, goal_dir, goal_dist]
