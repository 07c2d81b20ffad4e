# @package _global_
# Curriculum stage 2 of thesis Table 5, forked from a stage-1 agent of stage1_best
# (curriculum.start_from=<its run>/checkpoints/ckpt_0000075000.pt), with that agent's 20 Hz decisions,
# observation and reward (not in the thesis):
#   python train.py +experiment=stage2_from_stage1_20hz_safe_path seed=S curriculum.start_from=<checkpoint>
# The weights, replay, observation statistics and SAC temperature carry over (the curriculum defaults); stage 2
# runs a fixed 75 000 decisions of 0.05 s (150 000 thesis steps), with the gate
# evaluating (and logging) on 100 episodes every 12 500 decisions.
defaults:
  - stage1_best
  - override /pipeline: curriculum

curriculum:
  order: [stage2]
  budgets:
    stage2: [75000, 75000]
  gate:
    every_frames: 12500
  stages:
    stage2:
      params:
        # what the stage-1 preset changed in its env, applied to stage 2's (45 s at 20 Hz, as 1800 at 40 Hz)
        substeps: ${env.params.substeps}
        max_steps: 900
        observation: ${env.params.observation}
        goal_metric: ${env.params.goal_metric}
        path_margin: ${env.params.path_margin}
        path_cost: ${env.params.path_cost}
