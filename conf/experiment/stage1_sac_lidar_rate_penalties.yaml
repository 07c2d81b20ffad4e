# @package _global_
# stage1_sac_lidar_rate with heavier penalties for the two failure kinds its fresh re-test found (README "SAC on
# curriculum stage 1", failure breakdown): standing still (stall 0.01 -> 0.05 per step) and collisions
# (-180 -> -270 on the last step). Not the thesis's weights.
defaults:
  - stage1_sac_lidar_rate

reward:
  terms:
    stall: {weight: 0.05}
    terminal: {collision: -270.0}
