# The algorithm env=car_dynamic runs with when no `algo=` is given.
defaults:
  - /algo/nrnh@_here_
  - _self_
