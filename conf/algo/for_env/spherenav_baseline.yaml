# The algorithm env=spherenav_baseline runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
