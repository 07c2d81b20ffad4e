# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align with 20 000 uniform random frames before the first update (5 000 in
# the base preset). With 5 000, seed 6 saw no success in 115k frames and its critic stayed flat in the action;
# with 20 000 the random actions reached the goal once (frame 9 400) and the run learned (0.900 fresh at 150k).
# The gate removes the reward for standing still; the warm-up makes a first success likely before learning
# starts. Measured over seeds 1, 2, 6, 7: no seed stalled; fresh 0.925 / 0.950 / 0.955 / 0.895, pooled 0.931
# [0.912, 0.947] (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align

train:
  init_random_frames: 20000
