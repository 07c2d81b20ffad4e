# Static arena (c) of NRNH-AR Fig. 7 (our design): arena (a) turned a quarter turn anticlockwise — the barrier
# stands up from the bottom wall, the car starts in the lower-right corner facing it and the cube waits beyond
# its top end. Ceilings, 30 steps, n = 100: memoryless rule 99 %, safe-random 98 %, random 51 %. A harder
# 2 × 2 m (c) is `car_maze_c`. Format: envs/car/layouts.py.
name: car_static_c
arena_size: 1.6
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.65, 0.55], size: [0.10, 1.10]}
start:
  regions: [{low: [1.25, 0.15], high: [1.45, 0.40]}]
  heading_deg: [165.0, 195.0]
target:
  regions: [{low: [0.60, 1.20], high: [0.85, 1.45]}]
