"""Reads a gymnasium ``info`` dict into the TensorDict with a fixed spec.

torchrl's default reader needs NumPy values and a spec up front; our envs keep ``info`` torch-free and
self-describing (same keys at reset and step), so the spec is inferred once from a reset ``info``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import torch
from tensordict import TensorDictBase
from torchrl.data import Composite, Unbounded
from torchrl.envs.libs.gym import default_info_dict_reader


def info_spec_from_sample(info: Mapping[str, Any], batch_size: tuple[int, ...] = ()) -> Composite:
    """Build a Composite spec from one ``info`` dict (numeric scalars and arrays only).

    ``batch_size`` is a vector env's ``(num_envs,)``: its ``info`` holds one row per copy (and a ``_<key>`` mask of
    the copies that reported it, which is skipped).
    """
    specs = {}
    for key, value in info.items():
        if key.startswith("_"):
            continue
        arr = np.asarray(value)
        if arr.dtype == np.dtype("O") or arr.dtype.kind in "USV":
            continue
        dtype = torch.from_numpy(np.zeros(1, dtype=arr.dtype)).dtype
        if dtype == torch.float64:
            dtype = torch.float32
        specs[key] = Unbounded(shape=arr.shape, dtype=dtype)
    return Composite(specs, shape=batch_size)


class NumpyInfoReader(default_info_dict_reader):
    """Like torchrl's reader, but converts plain Python scalars and casts to the declared dtype."""

    def __call__(self, info_dict: dict[str, Any], tensordict: TensorDictBase) -> TensorDictBase:
        spec = self.info_spec
        for key in self.keys:
            if key in info_dict:
                leaf = spec[key]
                value = torch.as_tensor(np.asarray(info_dict[key]), dtype=leaf.dtype).reshape(leaf.shape)
                tensordict.set(key, value)
            else:
                tensordict.set(key, spec[key].zero())
        return tensordict
