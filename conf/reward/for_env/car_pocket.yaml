# The reward env=car_pocket was designed with; `reward=<name>` picks another.
defaults:
  - /reward/nrnh@_here_
  - _self_
