# The reward env=spherenav_stage5 was designed with; `reward=<name>` picks another.
defaults:
  - /reward/spherenav_curriculum@_here_
  - _self_
