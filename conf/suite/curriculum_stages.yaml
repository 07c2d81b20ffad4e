# The six curriculum stages of thesis Table 5 as one suite: how an agent does on every stage, not only the one it
# trained on. Two uses:
#   transfer ahead: a stage-k agent on the later stages, before it trains there
#     python evaluate.py suite=curriculum_stages checkpoint=<curriculum run>/stage2
#   forgetting: the final (stage-6) agent back on the earlier stages
#     python evaluate.py suite=curriculum_stages checkpoint=<curriculum run>/stage6
# Every row writes out the five params that Table 5 varies (its preset's other values are the same in all stages).
defaults:
  - /env@base: spherenav_stage1

name: curriculum_stages
kind: evaluate
episodes: 100
seed_slot: 4
configurations:
  ST1: {axis: Stage, description: Table 5 stage 1,
        params: {n_static: 2, n_dynamic: 1, arena_size: 10.0, dynamic_speed_scale: 0.45, orbital_fraction: 0.0}}
  ST2: {axis: Stage, description: Table 5 stage 2,
        params: {n_static: 2, n_dynamic: 2, arena_size: 20.0, dynamic_speed_scale: 0.65, orbital_fraction: 0.0}}
  ST3: {axis: Stage, description: Table 5 stage 3,
        params: {n_static: 2, n_dynamic: 3, arena_size: 30.0, dynamic_speed_scale: 0.85, orbital_fraction: 0.0}}
  ST4: {axis: Stage, description: Table 5 stage 4,
        params: {n_static: 3, n_dynamic: 3, arena_size: 40.0, dynamic_speed_scale: 1.00, orbital_fraction: 0.0}}
  ST5: {axis: Stage, description: Table 5 stage 5,
        params: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}}
  ST6: {axis: Stage, description: Table 5 stage 6,
        params: {n_static: 4, n_dynamic: 5, arena_size: 50.0, dynamic_speed_scale: 1.40, orbital_fraction: 0.5}}

# Table 14: each stage's agent on its own stage (100 episodes each)
thesis:
  source: Table 14 (each stage's own agent)
  n: 100
  results:
    ST1: {success_rate: 0.81, collision_rate: 0.09, mean_return: 234.25, mean_length: 420.8}
    ST2: {success_rate: 0.98, collision_rate: 0.02, mean_return: 475.19, mean_length: 205.4}
    ST3: {success_rate: 0.97, collision_rate: 0.03, mean_return: 606.86, mean_length: 271.1}
    ST4: {success_rate: 0.99, collision_rate: 0.01, mean_return: 752.34, mean_length: 335.0}
    ST5: {success_rate: 0.96, collision_rate: 0.04, mean_return: 875.30, mean_length: 416.8}
    ST6: {success_rate: 0.97, collision_rate: 0.03, mean_return: 879.08, mean_length: 409.8}
