# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k with the observation and the action in the goal frame
# (env.params.frame=goal: +x points at the goal, lidar ray 0 along it; not in the thesis). The remaining
# stage-1 failures are detours round a box across the start-goal line (README "The failures sit in particular
# scenes"); in world axes the policy must learn that detour separately for every bearing of the goal, in the
# goal frame it is one situation. goal_rel and goal_dir are dropped: in this frame they are (d, 0) and (1, 0).
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k

env:
  params:
    frame: goal
    observation: [lidar, lidar_rate, velocity, goal_dist]
# Measured over seeds 1, 2, 6, 7: fresh 0.910 / 0.925 / 0.945 / 0.915, pooled 0.924 [0.903, 0.940], against 0.931
# in world axes on the same seeds and episodes (paired p = 0.57; README "The goal frame does not help either").
