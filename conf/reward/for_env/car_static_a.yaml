# The reward env=car_static_a was designed with; `reward=<name>` picks another.
defaults:
  - /reward/nrnh@_here_
  - _self_
