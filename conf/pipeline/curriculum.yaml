# @package _global_
# Thesis section 3.4: six gated curriculum stages (Table 5) trained in sequence with one SAC agent.
# Stage envs are the env group's configs, so any of their values can be overridden, e.g.
#   curriculum.stages.stage3.params.n_dynamic=4
defaults:
  - /env@curriculum.stages.stage1: spherenav_stage1
  - /env@curriculum.stages.stage2: spherenav_stage2
  - /env@curriculum.stages.stage3: spherenav_stage3
  - /env@curriculum.stages.stage4: spherenav_stage4
  - /env@curriculum.stages.stage5: spherenav_stage5
  - /env@curriculum.stages.stage6: spherenav_stage6
  - override /env: spherenav_stage1
  - override /reward: spherenav_curriculum
  - override /algo: sac

job: curriculum

curriculum:
  # which stages run, in order
  order: [stage1, stage2, stage3, stage4, stage5, stage6]
  # multiplies every budget and the gate period, so the whole curriculum fits a small machine
  budget_scale: 1.0
  # [minimum, maximum] frames per stage (Table 5 "Timesteps")
  budgets:
    stage1: [300000, 500000]
    stage2: [500000, 800000]
    stage3: [800000, 1200000]
    stage4: [1200000, 1800000]
    stage5: [1500000, 2500000]
    stage6: [1800000, 3000000]
  gate:
    every_frames: 25000
    episodes: 100
    success_rate: 0.75
    collision_rate: 0.15
    window: 3
    max_success_std: 0.05
    max_return_cv: 0.25
  # random-action frames at the start of every stage after the first (the first uses train.init_random_frames);
  # the weights carry over, so by default later stages explore with the policy from their first step
  later_init_random_frames: 0
  # what happens when a stage uses its maximum budget without passing the gate: advance | stop
  on_budget: advance
  # carried from stage to stage (true) or reset (false); the weights always carry.
  # The published code reset all three; the thesis does not say.
  carry:
    replay: true
    obs_norm: true
    entropy: true
