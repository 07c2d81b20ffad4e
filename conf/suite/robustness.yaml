# A trained SphereNav agent on its own training env under graded perturbations toward hardware (envs/perturb):
# one axis per perturbation, strength 0 first (the unperturbed robot), and one combined configuration. Every
# configuration replays the same episodes (same_episodes: the perturbations draw from their own stream), so
# strengths and agents compare paired, episode by episode.
#   python evaluate.py suite=robustness checkpoint=zoo:curriculum_s1_stage5
# The report gives, per axis, the strength at which success falls below 90 % and below 50 % of the unperturbed
# rate (nrnh_torchrl/evaluation/robustness.py), and stress_axes.png plots success against strength.
name: robustness
kind: evaluate
base: checkpoint
episodes: 100
seed_slot: 5
same_episodes: true
fixed: {}
axes:
  lidar_noise: {label: Lidar range noise σ, unit: m, prefix: RB-LN, param: perturb.lidar_noise_m,
                format: "{:.2f}", values: [0.0, 0.02, 0.05, 0.1, 0.2]}
  lidar_dropout: {label: Lidar ray dropout, unit: "", prefix: RB-LD, param: perturb.lidar_dropout,
                  format: "{:.2f}", values: [0.0, 0.1, 0.2, 0.3, 0.5]}
  action_delay: {label: Action delay, unit: steps, prefix: RB-AD, param: perturb.action_delay_steps,
                 format: "{:d}", values: [0, 1, 2, 3, 4]}
  action_noise: {label: Action noise σ, unit: "", prefix: RB-AN, param: perturb.action_noise,
                 format: "{:.2f}", values: [0.0, 0.1, 0.2, 0.4]}
  mass: {label: Robot mass ±, unit: "", prefix: RB-MS, param: perturb.mass_rel, format: "{:.2f}",
         values: [0.0, 0.1, 0.25, 0.5]}
  friction: {label: Lateral friction ±, unit: "", prefix: RB-FR, param: perturb.friction_rel, format: "{:.2f}",
             values: [0.0, 0.25, 0.5, 0.9]}
  obstacle_speed: {label: Obstacle speed ±, unit: "", prefix: RB-OS, param: perturb.obstacle_speed_rel,
                   format: "{:.2f}", values: [0.0, 0.25, 0.5, 0.9]}
configurations:
  RB-HW: {axis: combined, description: "lidar σ 0.05 m, 10 % dropout, 2-step delay together",
          params: {perturb: {lidar_noise_m: 0.05, lidar_dropout: 0.1, action_delay_steps: 2}}}
robustness:
  fractions: [0.9, 0.5]
