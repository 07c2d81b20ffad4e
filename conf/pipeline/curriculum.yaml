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
  # fork: the first stage of `order` starts from this finished stage's agent (a checkpoint file or a stage folder
  # such as <run dir>/stage1), handed over as at a stage boundary (carry switches and later_init_random_frames
  # apply), e.g. to compare carry against reset without training stage 1 again
  start_from: null
  # what happens when a stage uses its maximum budget without passing the gate: advance | stop
  on_budget: advance
  # carried from stage to stage (true) or reset (false); the weights always carry.
  # The published code reset all three; the thesis does not say.
  carry:
    replay: true
    obs_norm: true
    entropy: true

  # rehearsal (not in the thesis): each stage draws this share of its training episodes from earlier stages'
  # scenes, split evenly among them, against forgetting them (README "Rehearsal"); the gate evaluates the stage
  # alone. stages: the ones rehearsed (null = every stage listed before this one in curriculum.stages, which
  # includes a fork's parent stages).
  rehearsal:
    fraction: 0.0
    stages: null

  # Thesis Table 14 (100 evaluation episodes per stage), beside ours in <run dir>/curriculum.md
  thesis:
    source: Table 14
    results:
      stage1: {success_rate: 0.81, collision_rate: 0.09, mean_length: 420.8, mean_return: 234.25, std_return: 416.54}
      stage2: {success_rate: 0.98, collision_rate: 0.02, mean_length: 205.4, mean_return: 475.19, std_return: 66.25}
      stage3: {success_rate: 0.97, collision_rate: 0.03, mean_length: 271.1, mean_return: 606.86, std_return: 95.21}
      stage4: {success_rate: 0.99, collision_rate: 0.01, mean_length: 335.0, mean_return: 752.34, std_return: 74.76}
      stage5: {success_rate: 0.96, collision_rate: 0.04, mean_length: 416.8, mean_return: 875.30, std_return: 174.87}
      stage6: {success_rate: 0.97, collision_rate: 0.03, mean_length: 409.8, mean_return: 879.08, std_return: 137.62}
