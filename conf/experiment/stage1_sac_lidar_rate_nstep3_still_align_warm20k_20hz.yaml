# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k deciding at 20 Hz instead of 40 Hz (not in the thesis): each
# env step runs 12 physics substeps (0.05 s) instead of 6, and every count and per-step weight is rescaled so the
# task is the same in simulated time. Why: at the frozen states of stage-1 freezing timeouts the twin critics are
# nearly flat in the action (medians: min Q varies by 2.8-4.1 over 96 actions, the best 0.8-2.0 above the actor's,
# which is zero force in 22 of 38 freezes; python -m nrnh_torchrl.studies.action_landscape), so SAC's entropy
# term, largest at the squashed Gaussian's centre, holds the mean at zero force. An action's effect on the return
# scales with how long it is held, so a longer decision period gives the critic a larger action signal (Tallec et
# al., 2019, on time discretisation).
# Frames here are 0.05 s decisions: 75 000 of them are the 150 000 thesis steps of 0.025 s.
# Measured (seeds 1, 2, 6, 7): fresh 0.955 / 0.950 / 0.920 / 0.925, pooled 0.938 [0.919, 0.952], against 0.931
# at 40 Hz with twice the updates (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k

env:
  params:
    substeps: 12
    # the same 45 s episode limit
    max_steps: 900

# per-step terms paid twice as much per (twice as long) step: the same reward per second
reward:
  terms:
    time: {weight: 0.03}
    control: {weight: 0.02}
    safety: {weight: 16.0}
    alignment: {weight: 0.4}
    slow: {weight: 0.08}
    goal_shaping: {weight: 0.5}
    # the same 0.16 m/s stall speed: 0.008 m per 0.05 s step
    stall: {weight: 0.02, threshold: 0.008}

algo:
  # the same horizon in seconds: 0.99 per 0.025 s
  gamma: 0.9801
  # 2 decisions = 4 thesis steps (the base preset looks 3 ahead)
  n_step: 2

train:
  total_frames: 75000
  init_random_frames: 10000
  checkpoint_every_frames: 12500
eval:
  every_frames: 12500
