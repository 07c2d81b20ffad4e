"""Running observation statistics at the cost of a few tensor ops per step.

torchrl's ``VecNormV2`` does its update and normalisation through TensorDict operations, which cost more per env
step than the PyBullet step itself. For the cases
the training envs of this project use (one observation key, statistics on the CPU, one env or a batch of envs
sharing one set of statistics with ``reduce_batch_dims=True``), :class:`LeanVecNorm` does the same arithmetic on the
stored leaf tensors directly. The results are
bit-identical (a test steps both side by side), and so are the state dict, checkpoints and every
``VecNormV2`` method, because it *is* a ``VecNormV2``. Any other case runs ``VecNormV2``'s own code.

One deliberate difference: the variance ``E[x^2] - E[x]^2`` is clamped at 0 before its square root.
``VecNormV2`` takes the root of a rounding-negative variance and returns NaN observations; with
``obs_norm.decay=1.0`` that happens on the first steps of a run, when consecutive observations are nearly
equal. Wherever ``VecNormV2``'s output is finite the two agree bit for bit.
"""

from __future__ import annotations

import math

import torch
from tensordict import TensorDictBase
from torchrl.envs.transforms import VecNormV2


def loc_scale(norm: VecNormV2, key: str) -> tuple[torch.Tensor, torch.Tensor]:
    """``norm``'s current (loc, scale) for ``key``, computed as ``VecNormV2._get_loc_scale`` does, on plain tensors.

    A decay of 1 (cumulative statistics) needs no bias correction, as in ``VecNormV2``. The variance is clamped
    at 0 (see the module docstring).
    """
    loc, var, count = norm._loc.get(key), norm._var.get(key), norm._count.get(key)
    var = var - loc.pow(2)
    if norm.decay != 1.0:
        correction = (1 - (count * math.log(norm.decay)).exp()).to(loc.dtype)
        loc, var = loc / correction, var / correction
    return loc, var.clamp_min(0.0).sqrt().clamp_min(norm.eps)


class LeanVecNorm(VecNormV2):
    """``VecNormV2`` with a plain-tensor step for a single key, of one env or of a batch of envs sharing one set of
    statistics (see the module docstring)."""

    def _lean(self, next_tensordict: TensorDictBase) -> bool:
        return (
            self.stateful
            and self._loc is not None
            and len(self.in_keys) == 1
            and list(self.out_keys) == list(self.in_keys)
            and self.in_keys[0] in next_tensordict.keys()  # (resets run with missing keys tolerated)
            and (next_tensordict.batch_dims == 0 or (next_tensordict.batch_dims == 1 and self.reduce_batch_dims))
            and next_tensordict.device in (None, torch.device("cpu"))
        )

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        if not self._lean(next_tensordict):
            return super()._step(tensordict, next_tensordict)
        key = self.in_keys[0]
        x = next_tensordict.get(key)
        with self.lock:
            if not self.frozen:  # VecNormV2._stateful_update: one env, or a batch reduced to its mean
                count = self._count.get(key)
                if next_tensordict.batch_dims:
                    n = next_tensordict.numel()
                    count.add_(n)
                    weight = 1 - self.decay**n if self.decay != 1.0 else n / count
                    mean, mean_sq = x.mean(dim=(0,)), x.pow(2).mean(dim=(0,))
                else:
                    count.add_(1)
                    weight = 1 - self.decay if self.decay != 1.0 else 1 / count
                    mean, mean_sq = x, x.pow(2)
                self._loc.get(key).lerp_(mean, weight)
                self._var.get(key).lerp_(mean_sq, weight)
            loc, scale = loc_scale(self, key)
            next_tensordict.set(key, (x - loc) / scale)
        return next_tensordict
