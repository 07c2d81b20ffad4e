# UR3 reward, paper eqs. 9-11: progress normalised by the initial distance, + 0.25 while delta <= 5 %.
# out_of_bounds / unreachable are this project's optional penalties (-1 each), off as in the paper.
name: ur3
# terms whose weight is set to 0: a name or a list, e.g. `-m reward.ablate=null,safety,progress`
ablate: null
terms:
  progress:
    weight: 1.0
  reach_bonus:
    weight: 0.25
    threshold_pct: 5.0
  out_of_bounds:
    weight: 0.0
  unreachable:
    weight: 0.0
