# Weights & Biases through torchrl's WandbLogger. Offline by default: no account or network needed.
# With an account: logger.mode=online. Offline runs upload later with `wandb sync <run dir>/wandb/offline-run-*`.
backend: wandb
mode: offline
project: nrnh-torchrl
group: null
log_every_frames: 1000
