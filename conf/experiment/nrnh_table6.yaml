# @package _global_
# NRNH-AR Table 6 (and Figs. 11-12, Table 4): DQN, DDPG, TD3, SAC alone and NRNH-AR, DDPG-m, TD3-m, SAC-m (SSL + USL
# first) on static arena (a), 210 DRL episodes of at most 30 steps, over seeds; then NRNH-AR on the dynamic arena.
# Every run is an ordinary `python train.py ...` command (listed in table6.md), run `workers` at a time.
#   python train.py +experiment=nrnh_table6
#   python train.py +experiment=nrnh_table6 'nrnh_table6.seeds=[1]' nrnh_table6.models_dir=<perception run>/perception
defaults:
  - override /env: car_static_a
  - override /algo: nrnh
  - override /logger: csv
  - override /perception: paper

job: nrnh_table6
nrnh_table6:
  seeds: [1, 2, 3]
  # processes running at once (2 cores: 2)
  workers: 2
  drl_episodes: 210
  eval_episodes: 50
  # a folder with cnn2.pt; null = train CNN2 once with the `perception:` settings (the paper's) and share it
  models_dir: null
  methods:
    DQN: {algo: dqn, phases: [drl]}
    DDPG: {algo: ddpg, phases: [drl]}
    TD3: {algo: td3, phases: [drl]}
    SAC: {algo: sac, phases: [drl]}
    NRNH-AR: {algo: nrnh, phases: [ssl, usl, drl]}
    # NRNH-AR with eq. 12's actor loss as printed (no imitation term in the DRL phase); `overrides` are more
    # train.py overrides for one method's runs
    NRNH-AR-eq12: {algo: nrnh, phases: [ssl, usl, drl], overrides: [algo.imitation_weight=0.0]}
    DDPG-m: {algo: ddpg, phases: [ssl, usl, drl]}
    TD3-m: {algo: td3, phases: [ssl, usl, drl]}
    SAC-m: {algo: sac, phases: [ssl, usl, drl]}
  # run only these of `methods` (null = all), e.g. run_methods=[NRNH-AR]
  run_methods: null
  # the paper's §3.1 hyper-parameters for every method ("the same set ... across all three learning phases"):
  # lr 1e-3, gamma 0.9, tau 0.1, policy delay 2, replay 10 000, 250-200 networks; DRL batch 32, not the paper's 1
  # (see conf/algo/nrnh.yaml: with 1 the DRL phase never found the target in 150 episodes)
  algo_overrides:
    dqn: {gamma: 0.9, lr: 1.0e-3, batch_size: 32, buffer_size: 10000, hidden_sizes: [250, 200],
          target_update_interval: 100, epsilon: {start: 1.0, end: 0.05, anneal_frames: 3000}}
    ddpg: {gamma: 0.9, tau: 0.1, actor_lr: 1.0e-3, critic_lr: 1.0e-3, batch_size: 32, buffer_size: 10000,
           hidden_sizes: [250, 200]}
    td3: {gamma: 0.9, tau: 0.1, actor_lr: 1.0e-3, critic_lr: 1.0e-3, batch_size: 32, buffer_size: 10000,
          hidden_sizes: [250, 200], policy_delay: 2}
    sac: {gamma: 0.9, tau: 0.1, actor_lr: 1.0e-3, critic_lr: 1.0e-3, alpha_lr: 1.0e-3, batch_size: 32,
          buffer_size: 10000, hidden_sizes: [250, 200]}
    nrnh: {batch_size: 32}
  # more train.py overrides for every run (e.g. [pipeline.ssl.budget.steps=100])
  extra_overrides: []
  # extra runs of one method on other envs (paper: NRNH-AR 86 % in the dynamic arena)
  extra_envs:
    dynamic: {method: NRNH-AR, env: car_dynamic}
  # other arenas, run after the base arena's runs: name -> {env, methods}; a method with `init_from: <method>`
  # starts from the same seed's run of that method in the base arena (+experiment=nrnh_arenas)
  arenas: null
  # one agent's path from above: {arena: <name of arenas>, method: <one of its methods>, file: <png>}
  path_figure: null
  # the paper's Table 6 (%) and dynamic-arena result
  paper: {DQN: 81.90, DDPG: 56.19, TD3: 68.57, NRNH-AR: 97.62, DDPG-m: 86.19, TD3-m: 96.19, dynamic: 86.0}
  # a method "reaches" a success level when the success rate over this many consecutive DRL episodes does
  reach_window: 20
  reach_level: 0.9
  output_dir: null

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_nrnh_table6
