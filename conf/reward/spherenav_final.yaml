# Thesis §3.2.3 final reward for TD3 / SAC.
# Passed to the env as reward=; set a weight to 0 or delete a term to ablate it.
name: spherenav_final
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  progress: {weight: 8.0}
  time: {weight: 0.02}
  control: {weight: 0.01, norm: squared}
  safety: {weight: 4.0, margin: 0.55, power: 2.0, normalize: true}
  goal_shaping: {weight: 0.3, kind: tanh}
  terminal: {weight: 1.0, success: 150.0, collision: -120.0, timeout: 0.0}
