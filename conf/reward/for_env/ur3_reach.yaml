# The reward env=ur3_reach was designed with; `reward=<name>` picks another.
defaults:
  - /reward/ur3@_here_
  - _self_
