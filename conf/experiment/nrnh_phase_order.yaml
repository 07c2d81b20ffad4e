# @package _global_
# NRNH-AR's learning phases in other orders (not in the paper, which runs SSL -> USL -> DRL only): the tri-fold
# learner with SSL -> USL -> DRL (NRNH-AR), USL -> SSL -> DRL, SSL -> DRL, USL -> DRL and DRL alone, on Table 6's
# arena, seeds and DRL budget, with Table 6's columns and Table 4's quantities for every order.
#   python train.py +experiment=nrnh_phase_order
#   python train.py +experiment=nrnh_phase_order nrnh_table6.models_dir=<folder with cnn2.pt>
defaults:
  - nrnh_table6

nrnh_table6:
  methods:
    USL-SSL-DRL: {algo: nrnh, phases: [usl, ssl, drl]}
    SSL-DRL: {algo: nrnh, phases: [ssl, drl]}
    USL-DRL: {algo: nrnh, phases: [usl, drl]}
    DRL: {algo: nrnh, phases: [drl]}
  run_methods: [NRNH-AR, USL-SSL-DRL, SSL-DRL, USL-DRL, DRL]
  extra_envs: null
  table4_methods: [NRNH-AR, USL-SSL-DRL, SSL-DRL, USL-DRL, DRL]
  title: "NRNH-AR phase orders (tri-fold learner; NRNH-AR = SSL -> USL -> DRL)"
  figure: {file: phase_order.png, title: "DRL episode reward by phase order"}

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_nrnh_phase_order
