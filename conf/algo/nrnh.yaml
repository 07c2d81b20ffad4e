# NRNH-AR's own DRL phase (paper §2.5 eq. 12, hyper-parameters of §3.1): twin actors and critics, Adam lr 1e-3,
# gamma 0.9, tau 0.1, policy update every 2 iterations, replay 10 000; networks 250 -> 200 -> 1 (§2.3).
# Runs only inside the tri-fold pipeline (car envs); `algo=td3` / `ddpg` / `sac` there give TD3-m / DDPG-m / SAC-m.
name: nrnh
kind: trifold
action_space: continuous
gamma: 0.9
tau: 0.1
lr: 1.0e-3
# the paper's N = 1; with 1 the DRL phase found the target in 0 of 150 training episodes on car_static_a (seed 1,
# ground-truth case), with 32 in 12 of 150 and 10 % at evaluation, so the default is 32 (pipeline.ssl/usl too)
batch_size: 32
buffer_size: 10000
hidden_sizes: [250, 200]
policy_delay: 2
# Gaussian noise on the actor's output while training (not in the paper, which does not say how it explores);
# one macro-action bin is 0.5 wide
exploration_sigma: 0.2
# Q_p of eq. 12 scores the action taken (whose reward is r) or the predicted action a_p (nrnh_torchrl/nrnh/losses/drl.py)
critic_action: taken
# drop the bootstrap term after the target is seen (the equations have no terminal case)
mask_terminal: true
# lambda * (a_p - a_taken)^2 added to eq. 12's actor loss (losses/twin.py; as in SSL and USL); 0 = the paper's DRL
# phase. Why 1: the critic handed over from USL knows no reward yet, and climbing it alone spoilt the pre-trained
# actor for the first ~30 DRL episodes (car_static_a, seed 1: 41 of 60 training episodes successful with 0, 55 with 1)
imitation_weight: 1.0
