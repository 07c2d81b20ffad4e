# @package _global_
# One tri-fold phase on its own: `python train.py phase=drl env=car_static_a` (or env=dynamic, ...).
# Warm-started from the newest usl checkpoint under outputs/ (or init_from=<phase checkpoint or run dir>);
# without one it stops with a message saying how to make one.
defaults:
  - override /pipeline: trifold

job: trifold
pipeline:
  phases: [drl]
  require_init: true
