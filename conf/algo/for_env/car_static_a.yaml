# The algorithm env=car_static_a runs with when no `algo=` is given.
defaults:
  - /algo/nrnh@_here_
  - _self_
