# @package _global_
# NRNH-AR's protocol across arenas (paper §4, Figs. 7-8): the tri-fold learner trains SSL -> USL -> DRL in static
# arena (a); its DRL phase then goes on in arenas (b) and (c) from the arena-(a) agent of the same seed
# (NRNH-AR-a), while DQN, DDPG, TD3 and SAC train their DRL phase in (b) and (c) from scratch on the same DRL
# budget. Table 6's columns per arena, and the path of NRNH-AR-a in (c) from above (Fig. 8). The pocket arena (ours,
# envs/assets/layouts/car_pocket.yaml) traps the memoryless rule of C_c that solves (a)-(c), so there success has to
# be learnt beyond the SSL reflex; the tri-fold learner also trains all three phases there from scratch (NRNH-AR).
#   python train.py +experiment=nrnh_arenas
#   python train.py +experiment=nrnh_arenas nrnh_table6.models_dir=<folder with cnn2.pt>
defaults:
  - nrnh_table6

nrnh_table6:
  methods:
    NRNH-AR-a: {algo: nrnh, phases: [drl], init_from: NRNH-AR}
  run_methods: [NRNH-AR]
  extra_envs: null
  arenas:
    b: {env: car_static_b, methods: [NRNH-AR-a, DQN, DDPG, TD3, SAC]}
    c: {env: car_static_c, methods: [NRNH-AR-a, DQN, DDPG, TD3, SAC]}
    pocket: {env: car_pocket, methods: [NRNH-AR-a, NRNH-AR, DQN, DDPG, TD3, SAC]}
  path_figure: {arena: c, method: NRNH-AR-a, file: fig8_path_c.png}
  title: "NRNH-AR across arenas: tri-fold in (a), DRL in (b), (c) and the pocket arena against the baselines from scratch"

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_nrnh_arenas
