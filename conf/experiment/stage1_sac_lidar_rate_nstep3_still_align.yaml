# @package _global_
# stage1_sac_lidar_rate_nstep3 with no alignment bonus while the robot is (nearly) still. The thesis pays
# +0.2·(v̂·ĝ) every step; v̂ is the unit velocity, so a robot that jitters in place towards the goal earns the
# full bonus, +0.175 per step net of the time and stall penalties: standing still pays. Stalled seed 6 (no
# success in its first 115k frames; 39 of its 55 training timeouts had positive returns, up to +305) froze in
# open space. 0.16 m/s is the stall threshold, 0.004 m per 0.025 s step. Measured: seeds 3 and 8 at 0.955 and
# 0.950 fresh; it does not cure seed 6's stall (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3

reward:
  terms:
    alignment:
      min_speed: 0.16
