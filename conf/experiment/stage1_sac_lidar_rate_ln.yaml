# @package _global_
# stage1_sac_lidar_rate with a LayerNorm before each hidden ReLU of the two critics (algo.critic_layer_norm; in
# neither the thesis nor the published code). Worse than without it on stage 1 (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate

algo:
  critic_layer_norm: true
