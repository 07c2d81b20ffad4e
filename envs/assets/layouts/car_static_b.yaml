# Static arena (b) of NRNH-AR Fig. 7 (our design): arena (a) mirrored left to right, so the barrier hangs from
# the right wall and the search turns left instead of right (a policy trained on (a) must learn again, as in the
# paper, where (b) and (c) train their own DRL phase). Ceilings, 30 steps, n = 100: memoryless rule (left when both
# sides are free) 99 %, safe-random 98 %, random 44 %. A harder 2 × 2 m (b) is `car_maze_b`.
# Format: envs/car/layouts.py.
name: car_static_b
arena_size: 1.6
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [1.05, 0.95], size: [1.10, 0.10]}
start:
  regions: [{low: [1.20, 0.15], high: [1.45, 0.35]}]
  heading_deg: [75.0, 105.0]
target:
  regions: [{low: [0.15, 0.75], high: [0.40, 1.00]}]
