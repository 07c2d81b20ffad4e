# Thesis §3.2.2 refined safety-aware scene (the thesis's 4.8 m inset arena, modelled as 5 m).
name: spherenav_refined
id: SphereNav-v0
family: spherenav
intended_reward: spherenav_refined
# kwargs of gymnasium.make(id, **params); every preset value is listed so it can be overridden,
# e.g. env.params.n_dynamic=3. Explicit values win over the preset.
params:
  preset: refined
  arena_size: 5.0
  n_static: 0
  n_dynamic: 0
  goal: [4.0, 4.0]
  start_low: 0.8
  start_high: 1.8
  success_radius: 0.45
  max_steps: 1000
  observation: [lidar, goal_rel, position, velocity, goal_dist]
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
