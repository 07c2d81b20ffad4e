# The reward env=dynamic was designed with; `reward=<name>` picks another.
defaults:
  - /reward/nrnh@_here_
  - _self_
