# Static arena (a) of NRNH-AR Fig. 7, where SSL, USL and DRL are trained. Fig. 7 gives no dimensions; Fig. 8
# gives the search: forward, forward, blocked with C_c = 3 ([1 1 0]) -> turn right, forward, blocked -> CNN1 sees
# the cube in a side view. This 1.6 × 1.6 m arena reproduces that shape: the car starts in the lower-left
# corner facing the barrier, the corridor under it leads right, and the cube stands beyond the barrier's end.
# Measured ceilings, 30 steps (`python -m envs.car.scripted car_static_a --episodes 100`): a memoryless rule of
# C_c (forward while free, turn right when both sides are free) 97 %, SSL's safe-random actions 97 %, uniformly
# random actions 36 %. A harder 2 × 2 m maze is `car_maze_a`. Format: envs/car/layouts.py.
name: car_static_a
arena_size: 1.6
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.55, 0.95], size: [1.10, 0.10]}
start:
  regions: [{low: [0.15, 0.15], high: [0.40, 0.35]}]
  heading_deg: [75.0, 105.0]
target:
  regions: [{low: [1.20, 0.75], high: [1.45, 1.00]}]
