# @package _global_
# Curriculum stages 3-6 of thesis Table 5, forked from a finished stage-2 agent, at a budget a 2-core machine
# runs in a few hours: at most 80k frames per stage, the gate of section 3.4.4 every 20k frames (its stability
# window of 3 evaluations makes 60k the earliest advance). Give the stage-2 agent on the command line:
#   python train.py +experiment=curriculum_stages36 seed=3 curriculum.start_from=<curriculum_stages12 run>/stage2
# The weights, the observation statistics and SAC's temperature carry over from that checkpoint; the replay carries
# only when the stage-2 run saved it (train.save_replay_buffer=true).
defaults:
  - override /pipeline: curriculum

train:
  init_random_frames: 5000
  checkpoint_every_frames: 20000

curriculum:
  order: [stage3, stage4, stage5, stage6]
  budgets:
    stage3: [60000, 80000]
    stage4: [60000, 80000]
    stage5: [60000, 80000]
    stage6: [60000, 80000]
  gate:
    every_frames: 20000
