# The reward env=spherenav_baseline was designed with; `reward=<name>` picks another.
defaults:
  - /reward/spherenav_baseline@_here_
  - _self_
