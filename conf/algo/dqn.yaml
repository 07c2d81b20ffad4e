# DQN, paper Table 2 (gamma 0.95, Adam lr 3e-4, batch 64, replay 2000) with torchrl's DQNLoss.
# Not in the paper (this project's choices): network size, epsilon schedule, target-copy period.
name: dqn
kind: offpolicy
action_space: discrete
# observation the env should give this algorithm (conf/env/ur3_reach.yaml reads it)
env_obs: position
gamma: 0.95
lr: 3.0e-4
batch_size: 64
buffer_size: 2000
hidden_sizes: [64, 64]
# gradient updates between copies of the online net into the target net (paper: "every tau steps")
target_update_interval: 250
double_dqn: false
loss_function: l2
epsilon:
  start: 1.0
  end: 0.05
  anneal_frames: 20000
