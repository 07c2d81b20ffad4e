# @package _global_
# Thesis §3.3 / §4.3 algorithm selection: TD3 against SAC on the controlled static and dynamic scenes (Tables
# 11-12), then both on the four unseen scenes (Table 13). Hyperparameters of Table 4 (conf/algo/{sac,td3}.yaml).
#   python train.py -m +experiment=algo_selection algo=sac,td3 \
#       env=spherenav_controlled_static,spherenav_controlled_dynamic seed=1,2,3
#   python -m nrnh_torchrl.spherenav.algo_selection <multirun dir>
# The thesis does not state the training budget of these runs; total_frames (300k) is ours (why:
# docs/results/spherenav.md, "Algorithm selection").
defaults:
  - override /env: spherenav_controlled_static
  - override /reward: spherenav_controlled
  - override /algo: sac

train:
  total_frames: 300000
  init_random_frames: 5000
  checkpoint_every_frames: 50000
eval:
  episodes: 100
  every_frames: 50000
