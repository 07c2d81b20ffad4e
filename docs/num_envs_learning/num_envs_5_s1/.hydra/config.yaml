env:
  name: spherenav_stage1
  id: SphereNav-v0
  family: spherenav
  intended_reward: spherenav_curriculum
  params:
    preset: stage1
    arena_size: 10.0
    n_static: 2
    n_dynamic: 1
    dynamic_speed_scale: 0.45
    orbital_fraction: 0.0
    goal: null
    max_steps: 900
    success_radius: 0.55
    observation:
    - lidar
    - lidar_rate
    - goal_rel
    - velocity
    - goal_dir
    - goal_dist
    lidar_rays: 24
    lidar_range: null
    frame: world
    goal_metric: safe_path
    path_margin: 0.9
    path_cost: 4.0
    legacy_ground_contact_collision: false
    legacy_lidar_fraction: false
    force_shield: false
    substeps: 12
reward:
  name: spherenav_curriculum
  ablate: null
  terms:
    progress:
      weight: 12.0
    time:
      weight: 0.03
    control:
      weight: 0.02
      norm: squared
    safety:
      weight: 16.0
      margin: 0.9
      power: 2.0
      normalize: true
    alignment:
      weight: 0.4
      clip: null
      min_speed: 0.16
    slow:
      weight: 0.08
      margin: 1.1
      normalize: true
    goal_shaping:
      weight: 0.5
      kind: tanh
    stall:
      weight: 0.02
      threshold: 0.008
    terminal:
      weight: 1.0
      success: 220.0
      collision: -180.0
      timeout: 0.0
algo:
  name: sac
  kind: offpolicy
  action_space: continuous
  gamma: 0.9801
  tau: 0.005
  batch_size: 256
  buffer_size: 1000000
  hidden_sizes:
  - 128
  - 128
  actor_lr: 0.0003
  critic_lr: 0.0003
  alpha_lr: 0.0003
  alpha_init: 1.0
  target_entropy: auto
  loss_function: l2
  num_qvalue_nets: 2
  critic_layer_norm: false
  n_step: 1
  fast_losses: true
logger:
  backend: csv
  log_every_frames: 1000
job: auto
init_from: null
seed: 1
resume: null
device: cpu
threads: auto
train:
  total_frames: 50000
  frames_per_batch: 50
  num_envs: 5
  init_random_frames: 10000
  utd_ratio: 2
  checkpoint_every_frames: 12500
  save_replay_buffer: false
  exact_resume: false
  keep_checkpoints: 3
  progress_bar: false
  lr_schedule: constant
  lr_final_fraction: 0.1
  collector: sync
  collector_workers: 2
  async_collection: false
  failed_scene_replay:
    prob: 0.0
    max_replays: 2
    capacity: 256
obs_norm:
  enabled: true
  decay: 0.9999
  replay: raw
eval:
  episodes: 50
  every_frames: 12500
  seed_offset: 1000003
  final_episodes: ${eval.episodes}
perception:
  seed: ${seed}
  test_seed_offset: 1000
  threads: 1
  out_dir: perception
  dataset_dir: null
  collect:
    forward_prob: 0.6
    start_anywhere_prob: 0.5
    episode_steps: 40
    aim_prob: 0.5
    aim_distance:
    - 0.25
    - 1.2
    max_env_steps: 20000
  cnn2:
    dataset_size: 240
    test_size: 120
    balance: true
    augment: false
    epochs: 10
    lr: 0.001
    batch_size: 32
    input_size:
    - 150
    - 150
    size_sweep: []
    init_weights: null
  cnn1:
    dataset_size: 200
    test_size: 80
    balance: true
    augment: true
    epochs: 10
    lr: 0.001
    batch_size: 32
    input_size:
    - 150
    - 150
    width: 1.0
    init_weights: null
pipeline:
  name: trifold
  phases:
  - ssl
  - usl
  - drl
  init_from: ${init_from}
  require_init: false
  phase_eval_episodes: 20
  buffer_size: 10000
  perception:
    cnn2_in_loop: true
    models_dir: null
    cache_dir: outputs/perception_cache
  ssl:
    loss: ssl
    lr: 0.001
    tau: 0.1
    batch_size: 32
    actor_every: 2
    imitation_weight: 1.0
    warmup: 1
    safe_actions:
      '0':
      - forward
      '1':
      - left
      - right
      '2':
      - left
      '3':
      - right
      '4':
      - back
    level:
      rule: step
      step: 0.1
      top: 1.0
      T: 10
      agreement: action
      action_fraction: 1.0
      tolerance: 0.05
      stop: true
    budget:
      steps: 400
      episodes: null
  usl:
    loss: usl
    lr: 0.001
    gamma: 0.9
    tau: 0.1
    batch_size: 32
    actor_every: 2
    imitation_weight: 1.0
    warmup: 1
    exploration_sigma: 0.2
    critic_action: predicted
    mask_terminal: true
    real_actor_init: random
    level:
      rule: loss
      cap: 0.999
      top: 0.99
      T: 10
      stop: true
    budget:
      steps: 1000
      episodes: null
  drl:
    loss: drl
    warmup: 1
    level:
      rule: loss
      cap: 0.999
      top: 0.99
      T: 10
      stop: false
    budget:
      steps: null
      episodes: 60
