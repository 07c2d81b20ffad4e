# The algorithm env=dynamic runs with when no `algo=` is given.
defaults:
  - /algo/nrnh@_here_
  - _self_
