# The reward env=gym_pendulum was designed with; `reward=<name>` picks another.
defaults:
  - /reward/none@_here_
  - _self_
