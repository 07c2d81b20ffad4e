# No metric logger; summary.json, checkpoints and the console table are still written.
backend: none
log_every_frames: 1000
