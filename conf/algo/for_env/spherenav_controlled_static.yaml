# The algorithm env=spherenav_controlled_static runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
