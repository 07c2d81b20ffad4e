# Short name for the NRNH-AR dynamic arena: `env=dynamic` is `env=car_dynamic` under another name.
defaults:
  - car_dynamic
  - _self_

name: dynamic
