# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k with failed-scene replay (not in the thesis; prioritised level
# replay in its simplest form, envs/sim/scene_replay.py): 30 % of training episodes replay the scene (layout,
# obstacle motion, start) of an earlier failed training episode, each at most twice. The warm20k runs' fresh
# failures at 150k were concentrated on a few scenes (a start boxed in near a corner, a box between start and
# goal); 16 runs of the family fail the same fresh episodes far more often than chance. Evaluation envs never
# replay. Measured: README "SAC on curriculum stage 1".
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k

train:
  failed_scene_replay:
    prob: 0.3
