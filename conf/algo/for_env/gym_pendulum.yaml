# The algorithm env=gym_pendulum runs with when no `algo=` is given.
defaults:
  - /algo/sac@_here_
  - _self_
