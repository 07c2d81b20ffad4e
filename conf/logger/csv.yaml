# torchrl CSVLogger: one CSV per scalar under <run dir>/logs.
backend: csv
log_every_frames: 1000
