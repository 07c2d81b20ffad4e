# Thesis §3.3.3 / Table 13: the four unseen scenes used to choose between TD3 and SAC, built from the
# controlled static env (10 m arena, two boxes in a fixed layout, goal (7.8, 7.8)); starts are random, so the
# episodes differ (the published evaluation repeated one identical episode).
#   python evaluate.py suite=unseen checkpoint=<run trained on env=spherenav_controlled_static or _dynamic>
# Our reading of the scene descriptions (the thesis gives no more detail):
#   UA: 4 static boxes instead of 2 (same layout seed, two more boxes)
#   UB: 15 x 15 m arena, goal scaled with it (0.78 A)
#   UC: the controlled dynamic scene (two moving cylinders) with angular frequencies x 2
#   UD: the two boxes at other positions (another fixed layout seed)
defaults:
  - /env@base: spherenav_controlled_static

name: unseen
kind: evaluate
episodes: 100
seed_slot: 3
configurations:
  UA: {axis: Density, description: 4 static obstacles instead of 2, params: {n_static: 4}}
  UB: {axis: Arena, description: 15 x 15 m arena, params: {arena_size: 15.0, goal: [11.7, 11.7]}}
  UC: {axis: Speed, description: dynamic obstacles with omega x 2,
       params: {n_static: 0, n_dynamic: 2, layout_seed: 5, omega_range: [0.35, 0.95], dynamic_speed_scale: 2.0}}
  UD: {axis: Layout, description: obstacle positions shifted, params: {layout_seed: 11}}

# Table 13, SAC column (TD3's column under `td3`, for the report's reader)
thesis:
  source: Table 13 (SAC)
  n: 100
  results:
    UA: {success_rate: 0.00, collision_rate: 1.00, mean_return: -175.36}
    UB: {success_rate: 1.00, collision_rate: 0.00, mean_return: 402.52}
    UC: {success_rate: 0.73, collision_rate: 0.27, mean_return: 205.09}
    UD: {success_rate: 1.00, collision_rate: 0.00, mean_return: 330.77}
  td3:
    UA: {success_rate: 0.00, collision_rate: 1.00, mean_return: -170.25}
    UB: {success_rate: 0.00, collision_rate: 1.00, mean_return: -42.61}
    UC: {success_rate: 0.79, collision_rate: 0.21, mean_return: 226.79}
    UD: {success_rate: 0.00, collision_rate: 1.00, mean_return: -101.85}
