# A harder 2 × 2 m maze (`env.params.layout=car_maze_c`; our design, see car_static_a.yaml): a cluttered room of short blocks with
# two start areas and two target areas. Scripted ceilings (`python -m envs.car.scripted`):
# memoryless rules 12-18 %, random actions 11 % (n = 100), so arena (c) of Table 6 is car_static_c. Format: envs/car/layouts.py.
name: car_maze_c
arena_size: 2.0
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.60, 0.65], size: [0.30, 0.10]}
  - {center: [1.30, 0.55], size: [0.10, 0.35]}
  - {center: [0.95, 1.05], size: [0.25, 0.25]}
  - {center: [0.45, 1.45], size: [0.10, 0.40]}
  - {center: [1.50, 1.25], size: [0.35, 0.10]}
  - {center: [1.05, 1.65], size: [0.30, 0.10]}
start:
  regions:
    - {low: [0.25, 0.25], high: [0.50, 0.40]}
    - {low: [1.55, 0.25], high: [1.75, 0.40]}
  heading_deg: [45.0, 135.0]
target:
  regions:
    - {low: [0.20, 1.75], high: [0.40, 1.85]}
    - {low: [1.65, 1.55], high: [1.85, 1.85]}
