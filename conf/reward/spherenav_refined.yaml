# Thesis §3.2.2 refined safety-aware reward (capped progress, inverse goal shaping, alignment).
# Passed to the env as reward=; set a weight to 0 or delete a term to ablate it.
name: spherenav_refined
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  progress: {weight: 20.0, clip: [0.0, 0.5]}
  goal_shaping: {weight: 1.0, kind: inverse}
  alignment: {weight: 3.0, clip: [-0.5, 1.0]}
  control: {weight: 0.0005, norm: l2}
  safety: {weight: 5.0, margin: 0.6, power: 1.0, normalize: false}
  terminal: {weight: 1.0, success: 100.0, collision: -15.0, timeout: -5.0}
