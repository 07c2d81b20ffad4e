"""The NRNH-AR phases as TorchRL loss modules (paper §2.3–2.5): SSL (eqs. 1–3), USL (eqs. 4–9), DRL (eq. 12).

Stock losses (DQN, DDPG, TD3, SAC) come from ``torchrl.objectives`` through :mod:`nrnh_torchrl.algorithms`.
"""

from nrnh_torchrl.nrnh.losses.drl import NRNHDRLLoss
from nrnh_torchrl.nrnh.losses.ssl import SSLLoss
from nrnh_torchrl.nrnh.losses.usl import USLLoss

__all__ = ["NRNHDRLLoss", "SSLLoss", "USLLoss"]
