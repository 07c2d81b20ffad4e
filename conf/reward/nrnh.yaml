# NRNH-AR reward, paper eq. 11: +10 target detected, -1 collision (front blocked or contact), -0.1 otherwise.
# Mutually exclusive indicator terms (envs/car/reward.py); a weight is the magnitude of its case.
name: nrnh
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  target: {weight: 10.0}
  collision: {weight: 1.0}
  step: {weight: 0.1}
