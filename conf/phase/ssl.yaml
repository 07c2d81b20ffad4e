# @package _global_
# One tri-fold phase on its own: `python train.py phase=ssl env=car_static_a` (or env=dynamic, ...).
# SSL starts from fresh networks (or init_from=<phase checkpoint or run dir>).
defaults:
  - override /pipeline: trifold

job: trifold
pipeline:
  phases: [ssl]
  require_init: false
