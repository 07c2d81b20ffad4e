# @package _global_
# Curriculum stages 1-2 of thesis Table 5 with the gate of section 3.4.4, SAC, at most 150k frames per stage. The gate, evaluation and carry-over are the
# curriculum defaults (conf/pipeline/curriculum.yaml); the minimum budget keeps Table 5's ratio (300k / 500k).
defaults:
  - override /pipeline: curriculum

train:
  init_random_frames: 5000
  checkpoint_every_frames: 25000

curriculum:
  order: [stage1, stage2]
  budgets:
    stage1: [90000, 150000]
    stage2: [90000, 150000]
