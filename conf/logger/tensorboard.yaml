# torchrl TensorboardLogger: event files under <run dir>/logs.
backend: tensorboard
log_every_frames: 1000
