"""NRNH-AR (the tri-fold learner of the car robot): SSL, USL and DRL phases as TorchRL loss modules, the learning
level, phase hand-over, the view and collision-case transforms, perception (CNN1 / CNN2) and Table 6."""
