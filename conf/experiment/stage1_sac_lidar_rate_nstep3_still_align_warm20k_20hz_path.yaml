# @package _global_
# stage1_sac_lidar_rate_nstep3_still_align_warm20k_20hz with the reward's goal distance and direction taken
# along the shortest path round the static boxes (env.params.goal_metric=path, not in the thesis;
# envs/sim/path_distance.py). Why: the progress, alignment and goal-shaping terms pay for closing the straight
# line to the goal, so with a box across that line every way round first costs reward, and the stage-1 agents
# freeze in front of such boxes (README, "Why the freezes"). Along the path, getting round the box is progress
# from the first step. The observation, success and collisions are unchanged; only the reward differs.
defaults:
  - stage1_sac_lidar_rate_nstep3_still_align_warm20k_20hz

env:
  params:
    goal_metric: path
