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
    max_steps: 1800
    success_radius: 0.55
    observation:
    - lidar
    - goal_rel
    - velocity
    - goal_dir
    - goal_dist
    lidar_rays: 24
    lidar_range: null
    frame: world
    goal_metric: euclidean
    path_margin: 0.9
    path_cost: 4.0
    legacy_ground_contact_collision: false
    legacy_lidar_fraction: false
    force_shield: false
reward:
  name: spherenav_curriculum
  ablate: null
  terms:
    progress:
      weight: 12.0
    time:
      weight: 0.015
    control:
      weight: 0.01
      norm: squared
    safety:
      weight: 8.0
      margin: 0.9
      power: 2.0
      normalize: true
    alignment:
      weight: 0.2
      clip: null
    slow:
      weight: 0.04
      margin: 1.1
      normalize: true
    goal_shaping:
      weight: 0.25
      kind: tanh
    stall:
      weight: 0.01
      threshold: 0.004
    terminal:
      weight: 1.0
      success: 220.0
      collision: -180.0
      timeout: 0.0
algo:
  name: sac
  kind: offpolicy
  action_space: continuous
  gamma: 0.99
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
job: curriculum
init_from: null
seed: 3
resume: null
device: cpu
threads: auto
train:
  total_frames: 20000
  frames_per_batch: 50
  num_envs: 1
  init_random_frames: 5000
  utd_ratio: 1.0
  checkpoint_every_frames: 25000
  save_replay_buffer: false
  exact_resume: false
  keep_checkpoints: 3
  progress_bar: true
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
  every_frames: 5000
  seed_offset: 1000003
  final_episodes: ${eval.episodes}
curriculum:
  stages:
    stage1:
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
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
    stage2:
      name: spherenav_stage2
      id: SphereNav-v0
      family: spherenav
      intended_reward: spherenav_curriculum
      params:
        preset: stage2
        arena_size: 20.0
        n_static: 2
        n_dynamic: 2
        dynamic_speed_scale: 0.65
        orbital_fraction: 0.0
        goal: null
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
    stage3:
      name: spherenav_stage3
      id: SphereNav-v0
      family: spherenav
      intended_reward: spherenav_curriculum
      params:
        preset: stage3
        arena_size: 30.0
        n_static: 2
        n_dynamic: 3
        dynamic_speed_scale: 0.85
        orbital_fraction: 0.0
        goal: null
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
    stage4:
      name: spherenav_stage4
      id: SphereNav-v0
      family: spherenav
      intended_reward: spherenav_curriculum
      params:
        preset: stage4
        arena_size: 40.0
        n_static: 3
        n_dynamic: 3
        dynamic_speed_scale: 1.0
        orbital_fraction: 0.0
        goal: null
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
    stage5:
      name: spherenav_stage5
      id: SphereNav-v0
      family: spherenav
      intended_reward: spherenav_curriculum
      params:
        preset: stage5
        arena_size: 50.0
        n_static: 3
        n_dynamic: 4
        dynamic_speed_scale: 1.2
        orbital_fraction: 0.0
        goal: null
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
    stage6:
      name: spherenav_stage6
      id: SphereNav-v0
      family: spherenav
      intended_reward: spherenav_curriculum
      params:
        preset: stage6
        arena_size: 50.0
        n_static: 4
        n_dynamic: 5
        dynamic_speed_scale: 1.4
        orbital_fraction: 0.5
        goal: null
        max_steps: 1800
        success_radius: 0.55
        observation:
        - lidar
        - goal_rel
        - velocity
        - goal_dir
        - goal_dist
        lidar_rays: 24
        lidar_range: null
        frame: world
        goal_metric: euclidean
        path_margin: 0.9
        path_cost: 4.0
        legacy_ground_contact_collision: false
        legacy_lidar_fraction: false
        force_shield: false
  order:
  - stage1
  - stage2
  - stage3
  - stage4
  - stage5
  - stage6
  budget_scale: 1.0
  budgets:
    stage1:
    - 90000
    - 150000
    stage2:
    - 90000
    - 150000
    stage3:
    - 75000
    - 100000
    stage4:
    - 75000
    - 100000
    stage5:
    - 75000
    - 100000
    stage6:
    - 75000
    - 100000
  gate:
    every_frames: 25000
    episodes: 100
    success_rate: 0.75
    collision_rate: 0.15
    window: 3
    max_success_std: 0.05
    max_return_cv: 0.25
  later_init_random_frames: 0
  start_from: null
  on_budget: advance
  carry:
    replay: true
    obs_norm: true
    entropy: true
  rehearsal:
    fraction: 0.3
    stages: null
  thesis:
    source: Table 14
    results:
      stage1:
        success_rate: 0.81
        collision_rate: 0.09
        mean_length: 420.8
        mean_return: 234.25
        std_return: 416.54
      stage2:
        success_rate: 0.98
        collision_rate: 0.02
        mean_length: 205.4
        mean_return: 475.19
        std_return: 66.25
      stage3:
        success_rate: 0.97
        collision_rate: 0.03
        mean_length: 271.1
        mean_return: 606.86
        std_return: 95.21
      stage4:
        success_rate: 0.99
        collision_rate: 0.01
        mean_length: 335.0
        mean_return: 752.34
        std_return: 74.76
      stage5:
        success_rate: 0.96
        collision_rate: 0.04
        mean_length: 416.8
        mean_return: 875.3
        std_return: 174.87
      stage6:
        success_rate: 0.97
        collision_rate: 0.03
        mean_length: 409.8
        mean_return: 879.08
        std_return: 137.62
