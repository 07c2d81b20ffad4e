# @package env.params.perturb
# Training under an imperfect robot (envs/perturb/config.py lists every option with its units; all are off by
# default): noisy lidar with missed returns, a one-step command delay with noise, and per-episode randomised mass,
# friction and obstacle speed. For SphereNav envs:
#   python train.py +experiment=stage1_best +perturb=domain_randomisation
# One option alone: '+env.params.perturb={lidar_noise_m: 0.05}'.
lidar_noise_m: 0.05      # Gaussian range noise σ (m)
lidar_dropout: 0.1       # probability per ray and step of a missed return (reads max range)
action_delay_steps: 1    # commands act one control step late
action_noise: 0.1        # Gaussian σ added to each action component (action units, actions in [-1, 1])
mass_rel: 0.3            # mass × U(0.7, 1.3) per episode
friction_rel: 0.3        # lateral friction × U(0.7, 1.3) per episode
obstacle_speed_rel: 0.25 # moving obstacles' speed × U(0.75, 1.25) per episode
