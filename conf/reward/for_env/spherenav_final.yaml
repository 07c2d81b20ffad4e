# The reward env=spherenav_final was designed with; `reward=<name>` picks another.
defaults:
  - /reward/spherenav_final@_here_
  - _self_
