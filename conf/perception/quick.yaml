# Smaller perception budgets for the tri-fold default run (`python train.py`), so perception plus the three
# phases fit in 10 minutes on 2 cores. The paper's settings are conf/perception/paper.yaml.
defaults:
  - paper
  - _self_

collect:
  max_env_steps: 20000
cnn2:
  dataset_size: 240
  test_size: 120
  epochs: 10
  size_sweep: []
cnn1:
  dataset_size: 200
  test_size: 80
  epochs: 10
