# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k with failed-scene replay (not in the thesis; prioritised level
# replay in its simplest form, envs/sim/scene_replay.py): 30 % of training episodes replay the scene (layout,
# obstacle motion, start) of an earlier failed training episode, each at most twice. The family's fresh failures
# sit in particular scenes: of 200 fresh episodes, 9 were failed by at least 6 of 11 final checkpoints (0.011
# expected if runs failed independently of the episode), and every one of the 9 has a box across the straight
# start-goal line (47 % of the never-failed ones do). Evaluation envs never replay. Measured over seeds 1, 2, 6, 7:
# fresh 0.940 / 0.880 / 0.950 / 0.905, pooled 0.919 [0.898, 0.936], against 0.931 without replay (paired p = 0.31;
# seed 2 worse, p = 0.007): it does not help (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k

train:
  failed_scene_replay:
    prob: 0.3
