# The algorithm env=spherenav_final runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
