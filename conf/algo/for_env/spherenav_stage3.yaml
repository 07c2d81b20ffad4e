# The algorithm env=spherenav_stage3 runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
