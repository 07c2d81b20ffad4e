# python search.py [search=<preset>] [search.trials=N] ...: an Optuna study whose trials are train.py runs
# (nrnh_torchrl/core/study.py). Parallel workers on one study:
#   python search.py -m search.worker=0,1 hydra/launcher=local      (or hydra/launcher=slurm on a cluster)
defaults:
  - search: stage1_sac
  - _self_

hydra:
  run:
    dir: ${search.study_dir}/.hydra_runs/${now:%Y-%m-%d_%H-%M-%S}_w${search.worker}
  sweep:
    dir: ${search.study_dir}/.hydra_runs/${now:%Y-%m-%d_%H-%M-%S}
    subdir: w${search.worker}
  job:
    chdir: false
