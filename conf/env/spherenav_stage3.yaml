# Thesis §3.4.2 curriculum stage 3 (Table 5 row 3).
name: spherenav_stage3
id: SphereNav-v0
family: spherenav
intended_reward: spherenav_curriculum
# kwargs of gymnasium.make(id, **params); every preset value is listed so it can be overridden,
# e.g. env.params.n_dynamic=3. Explicit values win over the preset.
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
  observation: [lidar, goal_rel, velocity, goal_dir, goal_dist]
  # lidar: number of rays (the observation grows with it) and range in metres (null: max(10, 0.35 * arena))
  lidar_rays: 24
  lidar_range: null
  # world: the thesis's world axes; goal: observation and action turned so +x points at the goal (not in the thesis)
  frame: world
  # the reward's goal distance (not in the thesis): euclidean | path (shortest path round the boxes) |
  # safe_path (a metre within path_margin m of a box or wall costs up to 1 + path_cost)
  goal_metric: euclidean
  path_margin: 0.9
  path_cost: 4.0
  legacy_ground_contact_collision: false
  legacy_lidar_fraction: false
  force_shield: false
