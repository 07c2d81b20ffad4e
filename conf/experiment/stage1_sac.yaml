# @package _global_
# SAC on curriculum stage 1 (thesis Table 5 row 1), evaluated on 100 episodes every 25k frames (section 3.4.4).
defaults:
  - override /env: spherenav_stage1
  - override /reward: spherenav_curriculum
  - override /algo: sac

train:
  total_frames: 150000
  init_random_frames: 5000
  checkpoint_every_frames: 25000
eval:
  episodes: 100
  every_frames: 25000
