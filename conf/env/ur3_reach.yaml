# UR3 goal reaching (paper §4.1–4.3): six ±5 mm TCP moves by IK, 100 steps, one target drawn from target_seed.
# Box centres/sizes and the start point are not in the paper (defaults from environment notes §3, see
# envs/ur3/workspace.py). The observation follows the algorithm: tabular algos set algo.env_obs=cell (a TCP
# lattice index), deep ones position; `env.params.obs=...` still overrides it.
name: ur3_reach
id: UR3Reach-v0
family: ur3
intended_reward: ur3
params:
  obs: ${oc.select:algo.env_obs,position}
  # relative: target - TCP (3); absolute: TCP and target (6); both: TCP and target - TCP (6)
  position_obs: relative
  step_size: 0.005
  max_steps: 100
  # whether reaching delta <= success_pct ends the episode (the paper does not say; off keeps collecting R_s)
  terminate_on_reach: false
  success_pct: 5.0
  search_centre: [0.325, 0.0, 0.170]
  search_size: [0.20, 0.35, 0.30]
  target_centre: [0.325, 0.0, 0.095]
  target_size: [0.125, 0.25, 0.10]
  start: [0.325, 0.0, 0.27]
  # fixed: one target drawn from target_seed (or `target: [x, y, z]`), the same for training and evaluation;
  # per_episode: a new target each reset (position observations only)
  target_mode: fixed
  target_seed: 0
  target: null
  # JSON-lines log of every finished episode's TCP path; "{seed}" becomes the env's first reset seed
  episode_log: null
