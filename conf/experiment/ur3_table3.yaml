# @package _global_
# UR3 paper Table 3: Q-learning, SARSA, DQN and Deep SARSA on ur3_reach over seeds, with Table 3's episode counts;
# writes table3.md, table3.json and paths_3d.png into the run folder (nrnh_torchrl/ur3/table3.py).
#   python train.py +experiment=ur3_table3                      # full size
#   python train.py +experiment=ur3_table3 'ur3_table3.seeds=[1]' # one seed
defaults:
  - override /env: ur3_reach
  - override /reward: ur3
  - override /algo: q_learning
  - override /logger: csv

job: ur3_table3
ur3_table3:
  methods: [q_learning, sarsa, dqn, deep_sarsa]
  seeds: [1, 2, 3]
  # the target of each run, drawn inside the workspace from env.params.target_seed; [0] is the env's default target
  # (the single-target table). Table 3 over 20 random targets: 'ur3_table3.target_seeds=[0,1,...,19]'
  target_seeds: [0]
  # Table 3's "number of episodes"
  episodes:
    q_learning: 500
    sarsa: 800
    dqn: 500
    deep_sarsa: 500
  # per-method algo overrides, e.g. {dqn: {hidden_sizes: [32, 32]}}
  algo_overrides: {}
  # geomdl-style clamped B-spline over (up to control_points of) the path's points, sampled at `samples` points
  smoothing:
    degree: 3
    samples: 200
    control_points: 10
  # TCP limits for executing raw and smoothed paths (not in the paper)
  execution:
    v_max: 0.10
    a_max: 0.50
  # null: the Hydra run folder
  output_dir: null

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_ur3_table3

train:
  progress_bar: false
  checkpoint_every_frames: 1000000
eval:
  # the target is fixed and the greedy policy deterministic: one evaluation episode says it all
  episodes: 1
  every_frames: 10000
