"""TorchRL transforms that put NRNH-AR's perception between the car env and the agent (paper Fig. 1).

- :class:`ConcatViews`: the three views → O_co, CNN2's input.
- :class:`CollisionCaseEncoder`: frozen CNN2 → the collision case C_c (index 0..4; 0 when the front is free) and a
  5-vector (one-hot, or the class probabilities).
- :class:`TargetDetector`: frozen CNN1 on each view → "target seen"; optionally ends the episode with the success
  reward, which makes CNN1 the success signal (use the env with ``success_source=external``).

Each runs at reset and at step (``_reset`` is overridden: torchrl's default reset passes observations through
untouched) and declares its outputs in the observation spec. The networks are frozen: eval mode, no gradients,
and :meth:`train` cannot switch them back. Keys default to what ``nrnh_torchrl.core.envs.make_env`` gives for
``CarSearch-v0`` (``views`` observation, ``front_blocked`` / ``views_taken`` info entries); the perceived values
get their own keys (``cnn2_case``, ``cnn1_target``) beside the env's ground truth (``collision_case``,
``target_in_view``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import torch
from tensordict import TensorDictBase
from torch import nn
from torchrl.data import Bounded, Categorical, Composite
from torchrl.envs import Transform

from nrnh_torchrl.models.cnn import load_model
from nrnh_torchrl.nrnh.vision import concat_views, single_views

N_CASES = 5  # C_c = 0 (free ahead) and the four collision cases of Table 1
VECTOR_MODES = ("onehot", "probs")


def _frozen(model: nn.Module | str | Path) -> tuple[nn.Module, dict]:
    record: dict = {}
    if isinstance(model, str | Path):
        model, record = load_model(model)
    model.eval()
    for param in model.parameters():
        param.requires_grad_(False)
    return model, record


class _FrozenNet(Transform):
    """Holds a frozen network; :meth:`train` leaves it in eval mode."""

    def __init__(self, model: nn.Module, in_keys: Sequence, out_keys: Sequence) -> None:
        super().__init__(in_keys=list(in_keys), out_keys=list(out_keys))
        self.model = model

    def train(self, mode: bool = True) -> _FrozenNet:
        super().train(mode)
        self.model.eval()
        return self

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def _gate(self, td: TensorDictBase, key: str | None, batch: torch.Size) -> torch.Tensor:
        if key is None:
            return torch.ones(batch.numel(), dtype=torch.bool)
        if key not in td.keys(include_nested=True):
            raise KeyError(f"{type(self).__name__}: gate key {key!r} is missing; pass gate_key=None to run on every "
                           "frame, or build the env with nrnh_torchrl.core.envs.make_env (it reads the info entries)")
        return td.get(key).reshape(batch.numel(), -1).any(dim=1)


class ConcatViews(Transform):
    """(…, 3, H, W) uint8 views → O_co (…, 1, h, w) float in [0, 1] (side by side, area-resized to ``size``)."""

    def __init__(self, in_key: str = "views", out_key: str = "o_co", size: Sequence[int] | None = (150, 150)) -> None:
        super().__init__(in_keys=[in_key], out_keys=[out_key])
        self.size = None if size is None else tuple(int(s) for s in size)

    def _apply_transform(self, views: torch.Tensor) -> torch.Tensor:
        return concat_views(views, self.size)

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        return self._call(tensordict_reset)

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        views = observation_spec[self.in_keys[0]]
        *batch, _, h, w = views.shape
        size = self.size or (h, 3 * w)
        observation_spec[self.out_keys[0]] = Bounded(0.0, 1.0, shape=(*batch, 1, *size), dtype=torch.float32,
                                                     device=views.device)
        return observation_spec


class CollisionCaseEncoder(_FrozenNet):
    """Frozen CNN2: O_co → ``cnn2_case`` (int64 C_c ∈ 0..4) and ``cnn2_case_vector`` (float 5-vector).

    CNN2's four classes are C_c = 1..4. Where ``gate_key`` (the front sensor's flag) is false, nothing is in front
    and C_c = 0 without running the network. ``vector="onehot"`` gives the one-hot of C_c, ``"probs"`` the softmax
    probabilities placed at entries 1..4 (entry 0 = 1 on a free front).
    """

    def __init__(self, model: nn.Module | str | Path, in_key: str = "o_co", gate_key: str | None = "front_blocked",
                 out_key: str = "cnn2_case", vector_key: str = "cnn2_case_vector", vector: str = "onehot") -> None:
        if vector not in VECTOR_MODES:
            raise ValueError(f"vector={vector!r} is invalid; allowed: {', '.join(VECTOR_MODES)}")
        model, _ = _frozen(model)
        in_keys = [in_key] + ([gate_key] if gate_key else [])
        super().__init__(model, in_keys, [out_key, vector_key])
        self.gate_key, self.vector = gate_key, vector

    @torch.no_grad()
    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        o_co = next_tensordict.get(self.in_keys[0])
        batch = o_co.shape[:-3]
        x = o_co.reshape(-1, *o_co.shape[-3:])
        gate = self._gate(next_tensordict, self.gate_key, batch)
        index = torch.zeros(x.shape[0], dtype=torch.int64)
        vec = torch.zeros(x.shape[0], N_CASES)
        vec[:, 0] = 1.0
        if gate.any():
            probs = torch.softmax(self.model(x[gate]), dim=-1)
            index[gate] = probs.argmax(dim=-1) + 1
            if self.vector == "probs":
                vec[gate] = torch.cat([torch.zeros(probs.shape[0], 1), probs], dim=-1)
            else:
                vec[gate] = nn.functional.one_hot(index[gate], N_CASES).to(vec.dtype)
        next_tensordict.set(self.out_keys[0], index.reshape(batch))
        next_tensordict.set(self.out_keys[1], vec.reshape(*batch, N_CASES))
        return next_tensordict

    forward = _call

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        batch = observation_spec[self.in_keys[0]].shape[:-3]
        observation_spec[self.out_keys[0]] = Categorical(N_CASES, shape=batch, dtype=torch.int64)
        observation_spec[self.out_keys[1]] = Bounded(0.0, 1.0, shape=(*batch, N_CASES), dtype=torch.float32)
        return observation_spec


class TargetDetector(_FrozenNet):
    """Frozen CNN1 on each view → ``cnn1_target_views`` (bool, 3) and ``cnn1_target`` (bool, 1): any view seen.

    A view counts when CNN1's target probability ≥ ``threshold`` and views were taken (``gate_key``). With
    ``terminate=True`` a detection also sets ``terminated`` / ``done`` and, when ``success_reward`` is given,
    replaces the step's reward by it (eq. 11's +10).
    """

    def __init__(self, model: nn.Module | str | Path, in_key: str = "views", gate_key: str | None = "views_taken",
                 out_key: str = "cnn1_target", views_key: str = "cnn1_target_views", threshold: float = 0.5,
                 input_size: Sequence[int] | None = None, terminate: bool = False,
                 success_reward: float | None = None) -> None:
        model, record = _frozen(model)
        in_keys = [in_key] + ([gate_key] if gate_key else [])
        super().__init__(model, in_keys, [out_key, views_key])
        self.gate_key, self.threshold, self.terminate = gate_key, float(threshold), terminate
        self.success_reward = None if success_reward is None else float(success_reward)
        size = input_size or record.get("input_size")
        self.input_size = None if size is None else tuple(int(s) for s in size)

    @torch.no_grad()
    def _detect(self, td: TensorDictBase) -> tuple[torch.Tensor, torch.Tensor]:
        views = td.get(self.in_keys[0])
        batch = views.shape[:-3]
        images = single_views(views, self.input_size).reshape(-1, 3, 1, *(self.input_size or views.shape[-2:]))
        gate = self._gate(td, self.gate_key, batch)
        seen = torch.zeros(images.shape[0], 3, dtype=torch.bool)
        if gate.any():
            x = images[gate].reshape(-1, *images.shape[2:])
            p_target = torch.softmax(self.model(x), dim=-1)[:, 1].reshape(-1, 3)
            seen[gate] = p_target >= self.threshold
        return seen.reshape(*batch, 3), seen.any(dim=1).reshape(*batch, 1)

    def _call(self, next_tensordict: TensorDictBase) -> TensorDictBase:
        per_view, any_view = self._detect(next_tensordict)
        next_tensordict.set(self.out_keys[0], any_view)
        next_tensordict.set(self.out_keys[1], per_view)
        return next_tensordict

    forward = _call

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        next_tensordict = self._call(next_tensordict)
        if not self.terminate:
            return next_tensordict
        seen = next_tensordict.get(self.out_keys[0])
        for key in ("terminated", "done"):
            if key in next_tensordict.keys():
                next_tensordict.set(key, next_tensordict.get(key) | seen.reshape(next_tensordict.get(key).shape))
        if self.success_reward is not None and "reward" in next_tensordict.keys():
            reward = next_tensordict.get("reward")
            next_tensordict.set("reward", torch.where(seen.reshape(reward.shape),
                                                      torch.full_like(reward, self.success_reward), reward))
        return next_tensordict

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        batch = observation_spec[self.in_keys[0]].shape[:-3]
        observation_spec[self.out_keys[0]] = Categorical(2, shape=(*batch, 1), dtype=torch.bool)
        observation_spec[self.out_keys[1]] = Categorical(2, shape=(*batch, 3), dtype=torch.bool)
        return observation_spec
