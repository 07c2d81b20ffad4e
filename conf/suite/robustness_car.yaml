# The NRNH-AR car agent under graded perturbations of its ultrasonic sensor, its camera views (which reach CNN2, and
# CNN1, in the loop) and its command timing (envs/perturb); the layout and reading of suite=robustness.
#   python evaluate.py suite=robustness_car checkpoint=zoo:car_trifold_s1
name: robustness_car
kind: evaluate
base: checkpoint
episodes: 100
seed_slot: 6
same_episodes: true
fixed: {}
axes:
  sonar_noise: {label: Ultrasonic noise σ, unit: m, prefix: RC-SN, param: perturb.sonar_noise_m,
                format: "{:.2f}", values: [0.0, 0.02, 0.05, 0.1, 0.2]}
  missed_echo: {label: Missed echoes, unit: "", prefix: RC-ME, param: perturb.sonar_missed_echo,
                format: "{:.2f}", values: [0.0, 0.1, 0.2, 0.3, 0.5]}
  image_noise: {label: Image noise σ, unit: grey levels, prefix: RC-IN, param: perturb.image_noise,
                format: "{:.0f}", values: [0.0, 10.0, 20.0, 40.0, 80.0]}
  brightness: {label: Brightness shift, unit: grey levels, prefix: RC-BR, param: perturb.image_brightness,
               format: "{:.0f}", values: [0.0, 20.0, 40.0, 80.0]}
  contrast: {label: Contrast loss, unit: "", prefix: RC-CT, param: perturb.image_contrast, format: "{:.2f}",
             values: [1.0, 0.75, 0.5, 0.25]}
  blur: {label: Motion blur, unit: px, prefix: RC-BL, param: perturb.image_blur_px, format: "{:d}",
         values: [0, 3, 5, 9, 15]}
  action_delay: {label: Command delay, unit: steps, prefix: RC-AD, param: perturb.action_delay_steps,
                 format: "{:d}", values: [0, 1, 2, 3]}
robustness:
  fractions: [0.9, 0.5]
