# The pocket arena (our design, envs/assets/layouts/car_pocket.yaml): arena (c)'s car and sensors in a layout where
# the memoryless rule of C_c is trapped, so DRL must learn beyond the SSL reflex (docs/results/nrnh-ar.md).
defaults:
  - car_static_c
  - _self_

name: car_pocket
params:
  layout: car_pocket
