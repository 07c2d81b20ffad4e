# Thesis §3.5.1, Table 7: zero-shot transfer of the Stage-5 policy to 11 unseen configurations.
# Every configuration is `base` (the Stage-5 env, Table 5 row 5) with the listed params overridden; all five
# varied params are written out for every row, exactly as Table 7 lists them. (The thesis text calls the
# reference "3 static, 5 dynamic", but Table 5, Table 14 and Table 8 give Stage 5 four dynamic obstacles.)
# `thesis` holds Table 16; its intervals correspond to n = 200 episodes, not the stated 100.
defaults:
  - /env@base: spherenav_stage5

name: zero_shot
kind: evaluate
episodes: 100
# slot of this suite's configurations in the evaluation-seed scheme (nrnh_torchrl/evaluation/suites.py)
seed_slot: 0
configurations:
  ZS-D1: {axis: Density, description: Higher static density,
          params: {n_static: 5, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}}
  ZS-D2: {axis: Density, description: Higher dynamic density,
          params: {n_static: 3, n_dynamic: 7, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}}
  ZS-D3: {axis: Density, description: Mixed high-density,
          params: {n_static: 5, n_dynamic: 6, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}}
  ZS-S1: {axis: Speed, description: 25% above training,
          params: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.50, orbital_fraction: 0.0}}
  ZS-S2: {axis: Speed, description: 67% above training,
          params: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 2.00, orbital_fraction: 0.0}}
  ZS-A1: {axis: Arena, description: Unseen smaller arena,
          params: {n_static: 2, n_dynamic: 2, arena_size: 15.0, dynamic_speed_scale: 0.85, orbital_fraction: 0.0}}
  ZS-A2: {axis: Arena, description: Unseen larger arena,
          params: {n_static: 4, n_dynamic: 5, arena_size: 70.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}}
  ZS-M1: {axis: Motion, description: Fully orbital (unseen motion),
          params: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 1.0}}
  ZS-M2: {axis: Motion, description: Mixed orbital/sinusoidal,
          params: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.5}}
  ZS-H1: {axis: Combined, description: Density and speed combined,
          params: {n_static: 5, n_dynamic: 6, arena_size: 50.0, dynamic_speed_scale: 1.60, orbital_fraction: 0.0}}
  ZS-H2: {axis: Combined, description: Extreme density and speed,
          params: {n_static: 6, n_dynamic: 8, arena_size: 50.0, dynamic_speed_scale: 2.00, orbital_fraction: 0.0}}

# Table 16 (success_ci = the thesis's 95 % Wilson interval)
thesis:
  source: Table 16
  n: 200
  results:
    ZS-D1: {success_rate: 0.970, success_ci: [0.936, 0.986], collision_rate: 0.025, timeout_rate: 0.005,
            mean_return: 874.63, mean_length: 418.560}
    ZS-D2: {success_rate: 0.975, success_ci: [0.943, 0.989], collision_rate: 0.025, timeout_rate: 0.000,
            mean_return: 886.55, mean_length: 411.235}
    ZS-D3: {success_rate: 0.955, success_ci: [0.917, 0.976], collision_rate: 0.045, timeout_rate: 0.000,
            mean_return: 870.66, mean_length: 414.470}
    ZS-S1: {success_rate: 0.990, success_ci: [0.964, 0.997], collision_rate: 0.010, timeout_rate: 0.000,
            mean_return: 897.83, mean_length: 411.450}
    ZS-S2: {success_rate: 0.990, success_ci: [0.964, 0.997], collision_rate: 0.010, timeout_rate: 0.000,
            mean_return: 899.10, mean_length: 410.705}
    ZS-A1: {success_rate: 0.520, success_ci: [0.451, 0.588], collision_rate: 0.480, timeout_rate: 0.000,
            mean_return: 175.83, mean_length: 232.700}
    ZS-A2: {success_rate: 0.870, success_ci: [0.816, 0.910], collision_rate: 0.045, timeout_rate: 0.085,
            mean_return: 1133.06, mean_length: 757.340}
    ZS-M1: {success_rate: 0.970, success_ci: [0.936, 0.986], collision_rate: 0.030, timeout_rate: 0.000,
            mean_return: 881.30, mean_length: 406.080}
    ZS-M2: {success_rate: 0.970, success_ci: [0.936, 0.986], collision_rate: 0.030, timeout_rate: 0.000,
            mean_return: 881.42, mean_length: 408.395}
    ZS-H1: {success_rate: 0.975, success_ci: [0.943, 0.989], collision_rate: 0.025, timeout_rate: 0.000,
            mean_return: 885.17, mean_length: 418.395}
    ZS-H2: {success_rate: 0.935, success_ci: [0.892, 0.962], collision_rate: 0.065, timeout_rate: 0.000,
            mean_return: 859.73, mean_length: 415.725}
