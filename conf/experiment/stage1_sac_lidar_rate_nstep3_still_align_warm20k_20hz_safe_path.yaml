# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k_20hz with the reward's goal distance and direction taken from
# a clearance-weighted path field (env.params.goal_metric=safe_path, not in the thesis;
# envs/sim/safe_path_field.py): a metre within path_margin (0.9 m, the safety term's margin) of a box or wall
# costs up to 1 + path_cost. Why: along the exact shortest path (goal_metric=path) the shaping pulls the robot
# round each box at one robot radius, inside the safety margin, and 5 of the 9 freezes of seed 1 stopped there
# (clearance 0.58-0.77 m; README "Paying progress along the shortest path"). Here the cheapest route keeps out of
# the margin where there is room, so the shaping and the safety term pull the same way.
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k_20hz

env:
  params:
    goal_metric: safe_path
    path_margin: 0.9
    path_cost: 4.0
