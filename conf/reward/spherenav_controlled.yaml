# Thesis §3.3.2 reward of the controlled static and dynamic scenes.
# Passed to the env as reward=; set a weight to 0 or delete a term to ablate it.
name: spherenav_controlled
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  progress: {weight: 12.0}
  time: {weight: 0.015}
  control: {weight: 0.01, norm: squared}
  safety: {weight: 8.0, margin: 0.9, power: 2.0, normalize: true}
  alignment: {weight: 0.2, clip: null}
  slow: {weight: 0.04, margin: 1.1, normalize: false}
  stall: {weight: 0.01, threshold: 0.004}
  terminal: {weight: 1.0, success: 200.0, collision: -180.0, timeout: 0.0}
