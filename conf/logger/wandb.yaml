# Weights & Biases through torchrl's WandbLogger. Offline by default: no account or network needed.
# With an account: logger.mode=online. Offline runs upload later with `wandb sync <run dir>/wandb/offline-run-*`
# (a whole sweep: `wandb sync outputs/multirun/<date>/<time>/*/wandb/offline-run-*`).
backend: wandb
mode: offline
project: nrnh-torchrl
# wandb run group; null = the sweep folder's name (<date>_<time>) for jobs of a -m sweep, no group otherwise
group: null
log_every_frames: 1000
