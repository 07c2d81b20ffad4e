# DDPG, thesis section 3.1.3 baseline (lr 1e-3, Gaussian action noise sigma 0.1).
name: ddpg
kind: offpolicy
action_space: continuous
gamma: 0.99
tau: 0.005
batch_size: 256
buffer_size: 1000000
hidden_sizes: [256, 256]
actor_lr: 1.0e-3
critic_lr: 1.0e-3
exploration_sigma: 0.1
loss_function: l2
# true: a LayerNorm between each hidden layer of the critic(s) and its ReLU (not in the thesis or the paper)
critic_layer_norm: false
# n > 1: each replay transition carries the discounted sum of n rewards and bootstraps with gamma^n
# (nrnh_torchrl/core/n_step.py; not in the thesis, which uses 1)
n_step: 1
# true (the default): SAC/TD3/DDPG losses computed on plain tensors (nrnh_torchrl/algorithms/fast_losses.py; the
# same maths, checked against torchrl's loss and its gradients in tests, about 1.5x the updates/s); false: torchrl's
# stock loss module
fast_losses: true
