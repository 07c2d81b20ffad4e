# Thesis §3.1 baseline: obstacle-free 5 m arena, start (1, 1), goal (4, 4), 28-dim observation, 500 steps.
name: spherenav_baseline
id: SphereNav-v0
family: spherenav
intended_reward: spherenav_baseline
# kwargs of gymnasium.make(id, **params); every preset value is listed so it can be overridden,
# e.g. env.params.n_dynamic=3. Explicit values win over the preset.
params:
  preset: baseline
  arena_size: 5.0
  n_static: 0
  n_dynamic: 0
  start: [1.0, 1.0]
  goal: [4.0, 4.0]
  success_radius: 0.3
  max_steps: 500
  observation: [lidar, position, velocity]
  substeps: 1
  spawn_height: 0.4625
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
