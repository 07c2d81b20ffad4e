# @package _global_
# Thesis Table 9 as published: baseline 5x5 env, baseline reward, DDPG (section 3.1.3: 50k steps, lr 1e-3,
# Gaussian noise 0.1), with the published code's bug that counts ground-plane contact as a collision.
defaults:
  - override /env: spherenav_baseline
  - override /reward: spherenav_baseline
  - override /algo: ddpg

env:
  params:
    legacy_ground_contact_collision: true
train:
  total_frames: 50000
  init_random_frames: 1000
  checkpoint_every_frames: 25000
eval:
  episodes: 100
  every_frames: 10000
