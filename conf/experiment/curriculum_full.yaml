# @package _global_
# All six curriculum stages of thesis Table 5 in one unbroken run, sized for a 2-core machine: stages 1-2 at
# most 150k frames, stages 3-6 at most 100k; the gate of section 3.4.4 every 25k frames, so 75k is the earliest
# advance. Two changes from the thesis (docs/results/spherenav.md): 128 x 128 networks (half the update cost of
# 256 x 256) and rehearsal of earlier stages on 30 % of the training episodes (against forgetting).
#   python train.py +experiment=curriculum_full seed=3
# Thesis sizes instead: algo.hidden_sizes=[256,256] curriculum.rehearsal.fraction=0
defaults:
  - override /pipeline: curriculum

algo:
  hidden_sizes: [128, 128]

train:
  init_random_frames: 5000
  checkpoint_every_frames: 25000

curriculum:
  budgets:
    stage1: [90000, 150000]
    stage2: [90000, 150000]
    stage3: [75000, 100000]
    stage4: [75000, 100000]
    stage5: [75000, 100000]
    stage6: [75000, 100000]
  rehearsal:
    fraction: 0.3
