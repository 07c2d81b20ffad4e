# A larger 2 × 2 m dynamic maze (`env=car_dynamic env.params.layout=car_maze_dynamic`): movable blocks that the scripted operator (env param `operator`)
# rearranges during the episode; the two blocks marked movable: false stay put. Format: envs/car/layouts.py.
name: car_maze_dynamic
arena_size: 2.0
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.80, 0.75], size: [0.40, 0.10]}
  - {center: [1.35, 0.70], size: [0.10, 0.40]}
  - {center: [0.60, 1.30], size: [0.10, 0.40]}
  - {center: [1.10, 1.20], size: [0.30, 0.10]}
  - {center: [1.50, 1.50], size: [0.10, 0.30]}
  - {center: [0.30, 1.00], size: [0.20, 0.10], movable: false}
  - {center: [1.70, 1.00], size: [0.20, 0.10], movable: false}
start:
  regions: [{low: [0.25, 0.25], high: [0.60, 0.50]}]
  heading_deg: [0.0, 90.0]
target:
  regions: [{low: [1.20, 1.65], high: [1.85, 1.85]}]
