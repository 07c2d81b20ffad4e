# @package _global_
# stage1_sac_lidar_rate_nstep3 with no alignment bonus while the robot is (nearly) still. The thesis pays
# +0.2·(v̂·ĝ) every step; v̂ is the unit velocity, so a robot that jitters in place towards the goal earns the
# full bonus, +0.175 per step net of the time and stall penalties: standing still pays. Stalled seeds (seed 6:
# no success in its first 115k frames, 83–94 % timeouts with positive returns of up to +270) froze in open
# space. 0.16 m/s is the stall threshold, 0.004 m per 0.025 s step (README "SAC on curriculum stage 1").
defaults:
  - stage1_sac_lidar_rate_nstep3

reward:
  terms:
    alignment:
      min_speed: 0.16
