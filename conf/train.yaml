# Entry config of train.py. Every choice a researcher sweeps is a config group; see README "Configuration".
defaults:
  - env: spherenav_final
  # each env's own reward (conf/reward/for_env/<env>.yaml); `reward=<name>` picks another
  - reward: for_env/${env}
  - algo: sac
  - logger: wandb
  - _self_
  # a learning phase or job preset (`phase=perception`, ...): global-package configs that come after this file
  - optional phase: null
  # multi-phase pipelines (`pipeline=curriculum`, ...)
  - optional pipeline: null

# train = one run; experiment presets may select another registered job (nrnh_torchrl/jobs.py)
job: train
seed: 1
# Continue an interrupted run: a run folder (its newest good checkpoint is used) or a checkpoint file.
resume: null
device: cpu
# Torch intra-op threads for the learner. "auto" = 1 (one learner thread; the facts note shows 2 threads
# competing with the simulator on 2 cores is far slower). Set an int to override.
threads: auto

train:
  total_frames: 20000
  frames_per_batch: 50
  init_random_frames: 2000
  # gradient updates per collected frame (update-to-data ratio)
  utd_ratio: 1.0
  checkpoint_every_frames: 5000
  save_replay_buffer: false
  keep_checkpoints: 3
  progress_bar: true

obs_norm:
  enabled: true
  decay: 0.9999

eval:
  episodes: 50
  every_frames: 5000
  # evaluation seeds are drawn from base seed + seed_offset, disjoint from training seeds
  seed_offset: 1000003
  # episodes of the final evaluation written to summary.json (defaults to eval.episodes)
  final_episodes: ${eval.episodes}

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${env.name}_${algo.name}_s${seed}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${env.name}_${algo.name}_s${seed}
  job:
    chdir: false
