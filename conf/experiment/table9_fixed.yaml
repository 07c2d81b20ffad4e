# @package _global_
# Thesis Table 9's DDPG baseline without the ground-contact bug: only walls count as collisions.
defaults:
  - table9_legacy
  - _self_

env:
  params:
    legacy_ground_contact_collision: false
