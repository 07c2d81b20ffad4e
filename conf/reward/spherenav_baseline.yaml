# Thesis §3.1.2 baseline reward: −0.1·d_t per step, +100 success, −100 collision.
# Passed to the env as reward=; set a weight to 0 or delete a term to ablate it.
name: spherenav_baseline
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  distance: {weight: 0.1}
  terminal: {weight: 1.0, success: 100.0, collision: -100.0, timeout: 0.0}
