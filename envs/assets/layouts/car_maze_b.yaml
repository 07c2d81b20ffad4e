# A harder 2 × 2 m maze (`env.params.layout=car_maze_b`; our design, see car_static_a.yaml): a corridor that bends twice, the start
# and the target at its two ends. Scripted ceilings (`python -m envs.car.scripted`):
# no scripted policy finds the target in 30 steps (0 of 100 each), so arena (b) of Table 6 is car_static_b. Format: envs/car/layouts.py.
name: car_maze_b
arena_size: 2.0
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.70, 0.95], size: [0.10, 1.30]}
  - {center: [1.30, 1.05], size: [0.10, 1.30]}
  - {center: [1.00, 0.30], size: [0.50, 0.10]}
  - {center: [1.00, 1.70], size: [0.50, 0.10]}
start:
  regions: [{low: [0.25, 0.25], high: [0.45, 0.60]}]
  heading_deg: [45.0, 135.0]
target:
  regions: [{low: [1.55, 1.20], high: [1.85, 1.85]}]
