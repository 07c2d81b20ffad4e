# The dynamic arena (NRNH-AR §3.2, Figs. 9–10): arena (a) with its barrier in two parts and one more block
# above it; the scripted operator (env param `operator`) shifts the movable ones during the episode, and the
# part marked movable: false stays put. Measured ceilings with the default operator, 30 steps: memoryless rule
# of C_c 98 %, safe-random 96 %, random 32 % (n = 100 each). A larger 2 × 2 m dynamic maze is
# `car_maze_dynamic`. Format: envs/car/layouts.py.
name: car_dynamic
arena_size: 1.6
wall_height: 0.30
wall_thickness: 0.05
block_height: 0.15
blocks:
  - {center: [0.30, 0.95], size: [0.60, 0.10], movable: false}
  - {center: [0.85, 0.95], size: [0.50, 0.10]}
  - {center: [0.70, 1.35], size: [0.30, 0.10]}
start:
  regions: [{low: [0.15, 0.15], high: [0.40, 0.35]}]
  heading_deg: [75.0, 105.0]
target:
  regions: [{low: [1.20, 0.75], high: [1.45, 1.00]}]
