# @package _global_
# One tri-fold phase on its own: `python train.py phase=usl env=car_static_a` (or env=dynamic, ...).
# Warm-started from the newest ssl checkpoint under outputs/ (or init_from=<phase checkpoint or run dir>);
# without one it stops with a message saying how to make one.
defaults:
  - override /pipeline: trifold

job: trifold
pipeline:
  phases: [usl]
  require_init: true
