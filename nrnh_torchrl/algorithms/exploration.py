"""Exploration wrappers for deterministic actors."""

from __future__ import annotations

from tensordict.nn import TensorDictModuleBase, TensorDictSequential
from torchrl.data import TensorSpec
from torchrl.modules import AdditiveGaussianModule


def gaussian_exploration(actor: TensorDictModuleBase, spec: TensorSpec, sigma: float) -> TensorDictSequential:
    """Actor + constant-σ Gaussian action noise, clipped to the action bounds (thesis §3.1.3: σ = 0.1)."""
    noise = AdditiveGaussianModule(spec=spec, sigma_init=float(sigma), sigma_end=float(sigma), annealing_num_steps=1)
    return TensorDictSequential(actor, noise)
