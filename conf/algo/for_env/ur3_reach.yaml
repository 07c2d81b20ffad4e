# The algorithm env=ur3_reach runs with when no `algo=` is given.
defaults:
  - /algo/q_learning@_here_
  - _self_
