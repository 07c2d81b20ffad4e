# NRNH-AR perception at the paper's settings (§2.2, Table 2; eta = 623, 50 epochs): what
# `python train.py phase=perception` trains. conf/perception/quick.yaml is the tri-fold default run's smaller one.
seed: ${seed}
# held-out sets are collected with seed + test_seed_offset (other episodes, other starts)
test_seed_offset: 1000
threads: 1
out_dir: perception
# a folder with datasets/*.npz from an earlier perception run, to reuse instead of collecting again
dataset_dir: null
# how the data-collecting car drives (nrnh_torchrl/nrnh/perception/data.py)
collect:
  forward_prob: 0.6
  start_anywhere_prob: 0.5
  episode_steps: 40
  aim_prob: 0.5
  aim_distance: [0.25, 1.2]
  max_env_steps: 60000
cnn2:
  # eta, the paper's database size (the published code used 800)
  dataset_size: 623
  test_size: 400
  balance: true
  # brightness jitter per batch (no mirroring: it would swap left and right); the paper trains without
  augment: false
  epochs: 50
  lr: 1.0e-3
  batch_size: 32
  input_size: [150, 150]
  # extra CNN2 trainings on the first N samples of the same database: loss / accuracy against its size
  size_sweep: [100, 200, 400]
  # a weights file to start from (a perception record or a state dict); with epochs: 0 it is only evaluated
  init_weights: null
cnn1:
  dataset_size: 800
  test_size: 400
  balance: true
  # random mirror + brightness jitter per batch
  augment: true
  epochs: 20
  lr: 1.0e-3
  batch_size: 32
  input_size: [150, 150]
  # MobileNetV3-small channel multiplier
  width: 1.0
  # a local MobileNetV3-small-style state dict (RGB first conv is folded to gray; other heads are skipped)
  init_weights: null
