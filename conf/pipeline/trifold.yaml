# @package _global_
# NRNH-AR tri-fold learning (paper §2.3-2.5, Fig. 1): SSL -> USL -> DRL on one set of networks, with CNN2 in the
# loop. The default of `python train.py` on the car envs. Phase order is `pipeline.phases` (any order, e.g.
# [usl, ssl, drl]); the DRL phase's algorithm is `algo=` (nrnh = eq. 12; td3 / ddpg / sac = TD3-m / DDPG-m / SAC-m;
# `pipeline.phases=[drl]` with any algo, dqn included, is that algorithm alone). Settings of one phase live under
# pipeline.<phase>; its loss is nrnh_torchrl/nrnh/losses/<phase>.py, its stop rule nrnh_torchrl/nrnh/learning_level.py.
defaults:
  - /perception: quick

pipeline:
  name: trifold
  phases: [ssl, usl, drl]
  # weights to start from: a phase checkpoint (<run dir>/phases/<n>_<phase>.pt) or a run dir (its newest one)
  init_from: ${init_from}
  # true: refuse to start without init_from or an earlier run's checkpoint of the previous phase (phase=usl / drl)
  require_init: false
  # evaluation episodes after each phase but the last (which uses eval.episodes)
  phase_eval_episodes: 20
  # one experience buffer for all phases (the paper's "experience buffer memory", 10 000)
  buffer_size: 10000
  perception:
    # CNN2 turns the three views into the collision case the networks see; false = the simulator's ground truth
    cnn2_in_loop: true
    # a folder holding cnn2.pt (e.g. <perception run>/perception); null = train with `perception:` settings, once,
    # into cache_dir (reused by later runs with the same env, seed and settings)
    models_dir: null
    cache_dir: outputs/perception_cache
  ssl:
    loss: ssl
    lr: 1.0e-3
    tau: 0.1
    # 32 as in the DRL phase (paper: 1); with 1, each update sees one state, mostly "nothing ahead"
    batch_size: 32
    actor_every: 2
    # our addition to eq. 2 (losses/ssl.py): + weight * (a_p - a_r)^2, the "labeled examples" of §2.3; 0 = eqs. 1-3
    imitation_weight: 1.0
    # updates start once the buffer holds this many experiences
    warmup: 1
    # the real action a_r: drawn at random from these for each collision case C_c (0 = nothing ahead)
    safe_actions:
      "0": [forward]
      "1": [left, right]
      "2": [left]
      "3": [right]
      "4": [back]
    # agreement: real and predicted actions pick the same macro action on at least action_fraction of the batch
    # ("matching real and predicted actions", §2.3; 1.0 = every sample); quality = |Q_r - Q_p| <= tolerance.
    # With every sample required, SSL does not reach its gate: the real action of collision case 1 is drawn at
    # random between left and right (safe_actions), which no prediction matches every time (docs/results/nrnh-ar.md)
    level: {rule: step, step: 0.1, top: 1.0, T: 10, agreement: action, action_fraction: 1.0, tolerance: 0.05,
            stop: true}
    budget: {steps: 400, episodes: null}
  usl:
    loss: usl
    lr: 1.0e-3
    gamma: 0.9
    tau: 0.1
    batch_size: 32
    actor_every: 2
    # as in SSL (losses/twin.py): without reward the critics cannot rank actions, and eq. 7 alone moved the SSL
    # actor from 0.95 to 0.15 success in 23 updates; the term keeps it near the replayed (SSL-labelled) actions
    imitation_weight: 1.0
    warmup: 1
    exploration_sigma: 0.2
    # Q_p = pi(C_c, a_p) as eq. 5 writes it, or the action taken
    critic_action: predicted
    mask_terminal: true
    # the real actor starts from random weights (paper) or as a copy of the predicted one
    real_actor_init: random
    level: {rule: loss, cap: 0.999, top: 0.99, T: 10, stop: true}
    budget: {steps: 1000, episodes: null}
  drl:
    loss: drl
    warmup: 1
    # A = 1 - L_critic is recorded (Table 4), but DRL trains its whole episode budget (Table 6: 210 episodes)
    level: {rule: loss, cap: 0.999, top: 0.99, T: 10, stop: false}
    budget: {steps: null, episodes: 60}
