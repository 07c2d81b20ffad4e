# Gymnasium's Pendulum-v1: a 3-dim sanity check for the continuous-control stack (no reward terms).
name: gym_pendulum
id: Pendulum-v1
family: gym
accepts_reward: false
params: {}
