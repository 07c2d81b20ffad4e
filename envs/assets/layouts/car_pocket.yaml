# The pocket arena (our design, `env=car_pocket`): the car starts at the mouth of a dead-end pocket, facing in, and
# the cube stands in the far top-left corner. Every memoryless rule of C_c drives in, is boxed in ([1 1 1]), backs
# off, sees the way ahead free and drives in again, for ever; SSL's safe-random actions do the same. A policy of
# what the agents observe finds the cube: `left_first` ("no previous action -> turn left, then the rule"; the
# one-hot last_action is all zeros only at the start) goes west, north along the left wall, and sees the cube from
# the top wall in 9 macro actions. So here success has to be learnt beyond the SSL reflex, which (a)-(c) never
# ask for.
# Measured, 30 steps, n = 100 (`python -m envs.car.scripted car_pocket --episodes 100`): memoryless rule (either
# side) 0 %, safe-random 0 %, uniformly random 13 %, left_first 93 % [86, 97]. Format: envs/car/layouts.py.
name: car_pocket
arena_size: 1.6
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.87, 0.75], size: [0.10, 0.50]}
  - {center: [1.33, 0.50], size: [0.10, 1.00]}
  - {center: [1.10, 1.05], size: [0.56, 0.10]}
start:
  regions: [{low: [1.07, 0.15], high: [1.13, 0.30]}]
  heading_deg: [87.0, 93.0]
target:
  regions: [{low: [0.12, 1.25], high: [0.30, 1.45]}]
