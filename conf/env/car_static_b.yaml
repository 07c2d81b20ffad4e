# NRNH-AR static arena (b) of Fig. 7 (DRL is trained and evaluated here). Every parameter of
# envs/car/config.py may be set under params; the layout file's format is in envs/car/layouts.py.
name: car_static_b
id: CarSearch-v0
family: car
intended_reward: nrnh
params:
  layout: car_static_b
  # discrete: 4 macro actions (DQN); continuous: one number in [-1, 1] cut into 4 bins (DDPG / TD3 / SAC)
  action_mode: discrete
  actions: [forward, left, right, back]
  max_steps: 30
  speed: 0.25
  forward_s: 1.0
  back_s: 0.5
  turn_segment_s: 0.29
  turn_repeats: 3
  obstacle_threshold: 0.25
  side_threshold: 0.25
  # servo angles from the car's right side (90 = ahead); the published code used [40, 85, 135]
  servo_angles_deg: [15.0, 90.0, 165.0]
  image_size: [150, 150]
  # when the three views are rendered: blocked (paper), always, never
  camera_trigger: blocked
  target_size: 0.06
  # a view "sees" the cube when at least this many of its pixels show (about 10 x 10 px: up to ~0.9 m away)
  target_min_pixels: 100
  # ground_truth: the simulator decides "target seen"; external: a TargetDetector (CNN1) transform does
  success_source: ground_truth
  operator: null
  # the agent's inputs (last_action: our addition, see car_static_a.yaml)
  observation: [ultrasonic, collision_case, last_action]
  # true: a Dict observation {observation, views}; false: the observation vector alone (a Box, no images)
  views_in_obs: true
