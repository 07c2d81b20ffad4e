# Tabular Q-learning, paper eq. 3 and Table 1 (500-1000 episodes, 100 steps, gamma 0.75, alpha 0.3).
# The epsilon schedule is not in the paper (this project's choice). Needs a Discrete observation: env_obs: cell.
name: q_learning
kind: tabular
method: q_learning
action_space: discrete
env_obs: cell
# training budget in episodes (Table 1's M; train.total_frames is not used by tabular runs)
episodes: 500
gamma: 0.75
alpha: 0.3
q_init: 0.0
epsilon:
  # linear: start -> end over decay_episodes; exponential: start * rate^episode, floored at end; constant: start
  schedule: linear
  start: 1.0
  end: 0.05
  decay_episodes: 250
  rate: 0.99
