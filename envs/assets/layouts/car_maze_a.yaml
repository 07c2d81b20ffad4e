# A harder 2 × 2 m maze (`env.params.layout=car_maze_a`): the target sits behind barriers in the far corner,
# and a memoryless agent of C_c reaches it in only ~20 % of 30-step episodes
# (`python -m envs.car.scripted car_maze_a`), so it is not the Table-6 arena (that is car_static_a).
# Format: envs/car/layouts.py.
name: car_maze_a
arena_size: 2.0
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.95, 0.80], size: [0.90, 0.10]}
  - {center: [0.45, 1.40], size: [0.10, 0.60]}
  - {center: [1.45, 1.35], size: [0.10, 0.70]}
  - {center: [1.05, 1.70], size: [0.40, 0.10]}
start:
  regions: [{low: [0.25, 0.25], high: [0.70, 0.50]}]
  heading_deg: [0.0, 90.0]
target:
  regions: [{low: [1.60, 1.55], high: [1.85, 1.85]}]
