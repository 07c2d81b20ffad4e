# The reward env=car_static_c was designed with; `reward=<name>` picks another.
defaults:
  - /reward/nrnh@_here_
  - _self_
