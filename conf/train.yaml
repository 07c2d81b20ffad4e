# Entry config of train.py. Every choice a researcher sweeps is a config group; see README "Configuration".
defaults:
  # the NRNH-AR car arena (a); `env=spherenav_stage1`, `env=ur3_reach`, ... select the other works' envs
  - env: car_static_a
  # each env's own reward and algorithm (conf/{reward,algo}/for_env/<env>.yaml); `reward=` / `algo=` pick others
  - reward: for_env/${env}
  - algo: for_env/${env}
  - logger: wandb
  - _self_
  # multi-phase pipelines: trifold (NRNH-AR SSL -> USL -> DRL, used by the car envs) or `pipeline=curriculum`
  - pipeline: trifold
  # one learning phase or job preset (`phase=usl`, `phase=perception`, ...); comes last so it can narrow the pipeline
  - optional phase: null

# auto: the tri-fold pipeline on the car envs, one training run (`train`) on the others; presets select their own
# job (nrnh_torchrl/jobs.py)
job: auto
# tri-fold: weights to start from (a phase checkpoint or a run dir); phase=usl / drl find the newest one if null
init_from: null
seed: 1
# Continue an interrupted run: a run folder (its newest good checkpoint is used) or a checkpoint file.
resume: null
# Where the learner runs: cpu | cuda | cuda:<index> | auto (a GPU where torch sees one). Off the CPU the networks,
# losses, optimiser states and replay buffer live on the GPU; the envs and a CPU twin of the policy act. A resumed
# run learns on the device its own command names (resume=<run> device=cuda), whatever the first run used.
device: cpu
# Torch intra-op threads for the learner. "auto" = 1 (one learner thread: 2 threads competing with the
# simulator on 2 cores are far slower). Set an int to override.
threads: auto

train:
  total_frames: 20000
  frames_per_batch: 50
  # training env copies stepped in lockstep as one batched env; frames_per_batch counts all copies' frames
  # and must be a multiple of num_envs; updates stay utd_ratio per frame
  num_envs: 1
  init_random_frames: 2000
  # gradient updates per collected frame (update-to-data ratio)
  utd_ratio: 1.0
  checkpoint_every_frames: 5000
  save_replay_buffer: false
  # bit-identical resume: also end the episode at every checkpoint, as a resumed run must (needs
  # save_replay_buffer=true); false = resume continues close to, not exactly like, an uninterrupted run
  exact_resume: false
  keep_checkpoints: 3
  progress_bar: true
  # learning rates of every optimiser over the run: constant (the papers' choice), or linear / cosine from the
  # configured rates at init_random_frames to lr_final_fraction x them at total_frames (nrnh_torchrl/core/lr_schedule.py)
  lr_schedule: constant
  lr_final_fraction: 0.1
  # which torchrl collector feeds the learner (nrnh_torchrl/core/collectors.py): sync (in this process, the only
  # bit-reproducible mode), async (one worker process: env stepping overlaps updates), multi_sync / multi_async
  # (collector_workers processes); the process modes share one set of observation statistics with this process
  collector: sync
  collector_workers: 2
  # older spelling of collector=async
  async_collection: false
  # training envs only (not in the papers; prioritised level replay in its simplest form, envs/sim/scene_replay.py):
  # with probability prob a training episode replays the scene of an earlier failed one, each at most
  # max_replays times, from a queue of capacity scenes. prob 0 = off (every scene drawn afresh, as in the thesis)
  failed_scene_replay:
    prob: 0.0
    max_replays: 2
    capacity: 256

obs_norm:
  enabled: true
  decay: 0.9999
  # raw: off-policy replay keeps raw observations and normalises each sampled batch with the current
  # statistics; normalized: it keeps them as normalised when collected, so a batch mixes statistics of
  # different ages
  replay: raw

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
