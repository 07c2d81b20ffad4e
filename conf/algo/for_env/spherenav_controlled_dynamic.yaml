# The algorithm env=spherenav_controlled_dynamic runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
