# @package _global_
# The best stage-1 configuration of this project (SphereNav curriculum stage 1, SAC; not in the thesis): the
# thesis's stage-1 env and curriculum reward with
#   - 128 x 128 networks at two updates per decision;
#   - each lidar ray's range rate in the observation;
#   - 2-step returns (4 thesis steps) and 10 000 random decisions before learning;
#   - no alignment bonus below 0.16 m/s (standing still and turning to the goal pays nothing);
#   - decisions at 20 Hz (12 physics substeps), with the step counts, per-step reward weights and discount
#     rescaled so the task in seconds is the thesis's (45 s episodes, the same horizon and stall speed);
#   - the reward's goal distance and direction taken along the cheapest path when a metre within path_margin of a
#     box or wall costs up to 1 + path_cost (envs/sim/safe_path_field.py), so shaping and safety pull one way.
# Each choice and its measured effect: docs/results/spherenav.md, "Stage 1: the ablation ladder".
#   python train.py +experiment=stage1_best seed=1
defaults:
  - stage1_sac

env:
  params:
    observation: [lidar, lidar_rate, goal_rel, velocity, goal_dir, goal_dist]
    substeps: 12
    max_steps: 900
    goal_metric: safe_path
    path_margin: 0.9
    path_cost: 4.0

reward:
  terms:
    time: {weight: 0.03}
    control: {weight: 0.02}
    safety: {weight: 16.0}
    alignment: {weight: 0.4, min_speed: 0.16}
    slow: {weight: 0.08}
    goal_shaping: {weight: 0.5}
    stall: {weight: 0.02, threshold: 0.008}

algo:
  hidden_sizes: [128, 128]
  gamma: 0.9801
  n_step: 2

train:
  utd_ratio: 2
  total_frames: 75000
  init_random_frames: 10000
  checkpoint_every_frames: 12500

eval:
  every_frames: 12500
