# @package search
# SAC on SphereNav curriculum stage 1 (the thesis's env and curriculum reward): the space the hand-made stage-1
# presets explored one override at a time (docs/results/spherenav.md, "Stage 1: the ablation ladder"), searched
# with Optuna's TPE sampler. A trial is `python train.py <base> <sampled overrides> seed=S` for each seed; its value
# is the mean final evaluated success rate.
#   python search.py                                   # one worker
#   python search.py -m search.worker=0,1,2,3 hydra/launcher=local
name: stage1_sac
study_dir: outputs/search/${.name}
base: [+experiment=stage1_sac, logger=csv, train.progress_bar=false]
objective: eval.success_rate
direction: null          # null = the objective's own (maximise success, minimise collisions, ...)
trials: 40               # finished trials the study needs, over all its workers
seeds: [1]
sampler: tpe             # tpe | random
seed: 0                  # sampler seed; worker k draws from seed + k
worker: 0
space:
  algo.actor_lr: {type: float, low: 1.0e-4, high: 1.0e-3, log: true}
  algo.critic_lr: {type: float, low: 1.0e-4, high: 1.0e-3, log: true}
  algo.hidden_sizes: {type: categorical, choices: ["[64,64]", "[128,128]", "[256,256]"]}
  algo.gamma: {type: categorical, choices: [0.98, 0.99, 0.995]}
  algo.n_step: {type: int, low: 1, high: 3}
  train.utd_ratio: {type: categorical, choices: [1, 2, 3]}
  train.init_random_frames: {type: categorical, choices: [5000, 10000, 20000]}
  reward.terms.safety.weight: {type: float, low: 4.0, high: 16.0}
  reward.terms.alignment.weight: {type: float, low: 0.0, high: 0.4}
  algo.critic_layer_norm: {type: categorical, choices: [false, true]}
  env.params.goal_metric: {type: categorical, choices: [euclidean, safe_path]}
  env.params.observation:
    type: categorical
    choices: ["[lidar,goal_rel,velocity,goal_dir,goal_dist]", "[lidar,lidar_rate,goal_rel,velocity,goal_dir,goal_dist]"]
