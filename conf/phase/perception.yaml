# @package _global_
# NRNH-AR perception (paper §2.2): drive the car in the simulator to build the two databases, train CNN2
# (collision case, Table 2) and CNN1 (target / no target), and report held-out accuracy and confusion matrices.
#   python train.py phase=perception env=car_static_a
# Writes <run dir>/perception/: cnn1.pt, cnn2.pt, metrics.json, confusion_cnn{1,2}.{png,json},
# loss_vs_size.png, training_curves.png, datasets/*.npz.
defaults:
  - override /perception: paper

job: perception

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${env.name}_perception_s${seed}
