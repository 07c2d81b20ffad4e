# The algorithm env=car_pocket runs with when no `algo=` is given.
defaults:
  - /algo/nrnh@_here_
  - _self_
