# Thesis §3.5.3, Table 8: out-of-distribution stress sweep, 24 configurations. Each axis varies one param of
# `fixed` (the Stage-5 training values) over `values`; configuration ids are <prefix>-<value> (ST-DYN-3, ...),
# formatted with `format`. `base` supplies everything else (the Stage-5 env, Table 5 row 5).
# `thesis` holds what §4.7 states per configuration (success rates, and the other rates where given) and the
# Table 18 summary by axis.
defaults:
  - /env@base: spherenav_stage5

name: stress_sweep
kind: evaluate
episodes: 50
seed_slot: 1
fixed: {n_static: 3, n_dynamic: 4, arena_size: 50.0, dynamic_speed_scale: 1.20, orbital_fraction: 0.0}
axes:
  dynamic_obstacles: {label: Dynamic obstacles, prefix: ST-DYN, param: n_dynamic, format: "{:d}",
                      values: [3, 5, 7, 9, 12]}
  static_obstacles: {label: Static obstacles, prefix: ST-STA, param: n_static, format: "{:d}",
                     values: [3, 5, 7, 10]}
  dynamic_speed: {label: Dynamic speed, prefix: ST-SPD, param: dynamic_speed_scale, format: "{:.2f}",
                  values: [1.20, 1.50, 1.80, 2.20, 3.00]}
  arena_size: {label: Arena size, prefix: ST-SZ, param: arena_size, format: "{:.0f}",
               values: [10.0, 25.0, 50.0, 70.0, 100.0]}
  orbital_fraction: {label: Orbital fraction, prefix: ST-ORB, param: orbital_fraction, format: "{:.2f}",
                     values: [0.0, 0.25, 0.50, 0.75, 1.00]}
# How the report names an axis's stable region, cliff point and breakdown (Table 18 gives no rule; this is ours):
# stable = SR >= SR at the training value - stable_drop; cliff = the first value, walking away from the training
# value, that is not stable; breakdown = SR < breakdown_success.
regions: {stable_drop: 0.05, breakdown_success: 0.5}

thesis:
  source: §4.7 text and Table 18
  n: 50
  results:
    ST-DYN-3: {success_rate: 0.98}
    ST-DYN-5: {success_rate: 1.00}
    ST-DYN-7: {success_rate: 0.98}
    ST-DYN-9: {success_rate: 1.00}
    ST-DYN-12: {success_rate: 1.00}
    ST-STA-3: {success_rate: 0.98, mean_length: 409.9}
    ST-STA-5: {success_rate: 0.98}
    ST-STA-7: {success_rate: 0.98}
    ST-STA-10: {success_rate: 0.96, mean_length: 426.4}
    ST-SPD-1.20: {success_rate: 0.98}
    ST-SPD-1.50: {success_rate: 0.98}
    ST-SPD-1.80: {success_rate: 0.98}
    ST-SPD-2.20: {success_rate: 0.96, success_ci: [0.865, 0.989]}
    ST-SPD-3.00: {success_rate: 0.98}
    ST-SZ-10: {success_rate: 0.18, collision_rate: 0.82}
    ST-SZ-25: {success_rate: 0.70, collision_rate: 0.28}
    ST-SZ-50: {success_rate: 0.98}
    ST-SZ-70: {success_rate: 0.86, timeout_rate: 0.10}
    ST-SZ-100: {success_rate: 0.36, collision_rate: 0.58, timeout_rate: 0.06}
    ST-ORB-0.00: {success_rate: 0.98}
    ST-ORB-0.25: {success_rate: 1.00}
    ST-ORB-0.50: {success_rate: 0.94}
    ST-ORB-0.75: {success_rate: 0.94}
    ST-ORB-1.00: {success_rate: 1.00}
  # Table 18
  axes:
    dynamic_obstacles: {range: 3 – 12, stable: 3 – 12 (all), cliff: None, breakdown: None}
    dynamic_speed: {range: 1.20 – 3.00 m/s, stable: 1.20 – 1.80, cliff: 2.20 m/s, breakdown: None}
    static_obstacles: {range: 3 – 10, stable: 3 – 7, cliff: "10", breakdown: None}
    arena_size: {range: 10 – 100 m, stable: 50 m only, cliff: 25 m, breakdown: "10 m, 100m"}
    orbital_fraction: {range: 0 – 100%, stable: 0 – 25%, cliff: 50%, breakdown: 75%}
