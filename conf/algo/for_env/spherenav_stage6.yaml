# The algorithm env=spherenav_stage6 runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
