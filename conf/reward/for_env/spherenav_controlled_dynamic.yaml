# The reward env=spherenav_controlled_dynamic was designed with; `reward=<name>` picks another.
defaults:
  - /reward/spherenav_controlled@_here_
  - _self_
