# The algorithm env=car_static_c runs with when no `algo=` is given.
defaults:
  - /algo/nrnh@_here_
  - _self_
