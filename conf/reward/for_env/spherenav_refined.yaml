# The reward env=spherenav_refined was designed with; `reward=<name>` picks another.
defaults:
  - /reward/spherenav_refined@_here_
  - _self_
