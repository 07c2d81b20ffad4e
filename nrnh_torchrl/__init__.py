"""nrnh-torchrl: TorchRL learning side (wrappers, algorithms, training loops, evaluation).

The simulation lives in the sibling package ``envs`` and never imports this one.
"""

__version__ = "0.1.0"
