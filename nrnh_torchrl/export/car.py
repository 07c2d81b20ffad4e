"""The NRNH-AR car's on-robot decision path: three camera views → CNN2 → collision case → actor → action.

When the front ultrasonic sensor fires, the camera takes three views [left, front, right]; :class:`CarDecision`
places them side by side (``vision.concat_views``: O_co, area-resized to CNN2's input), runs CNN2, turns its
four classes into the 5-entry collision-case vector (entry 0 = free ahead, so 0 here; one-hot of the argmax or the
softmax probabilities, as ``transforms.CollisionCaseEncoder``) and feeds ``[ultrasonic distance, vector]`` to the
actor. With a free front no views are taken; the actor alone runs on ``[distance, 1, 0, 0, 0, 0]``. An actor
trained with ``last_action`` in its observation (the car envs' default) also reads the one-hot of the previous
macro action (4 floats, zero before the first), an extra input of both graphs. The actor's value in [-1, 1] is cut
into 4 equal bins → forward / left / right / back (``envs.car.actions``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import torch
from torch import nn

from envs.car.actions import ACTION_NAMES
from nrnh_torchrl.core.errors import CheckpointError
from nrnh_torchrl.export.formats import Graph
from nrnh_torchrl.models.cnn import load_model
from nrnh_torchrl.nrnh.transforms import N_CASES, VECTOR_MODES
from nrnh_torchrl.nrnh.vision import concat_views, single_views

ACTOR_INPUTS = 1 + N_CASES  # [ultrasonic distance (m), collision-case vector]
PREVIOUS_ACTION = len(ACTION_NAMES)  # one-hot of the previous macro action, when the actor was trained with it
ACTOR_HIDDEN = (250, 200)
RANDOM_ACTOR = "random (no actor given)"


def car_actor(hidden: Sequence[int] = ACTOR_HIDDEN, n_in: int = ACTOR_INPUTS, seed: int | None = None) -> nn.Sequential:
    """The paper's actor layout: ReLU MLP ``n_in → 250 → 200 → 1`` with tanh, randomly initialised."""
    if seed is not None:
        torch.manual_seed(seed)
    sizes = [n_in, *hidden, 1]
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers += [nn.Linear(a, b), nn.ReLU() if i < len(sizes) - 2 else nn.Tanh()]
    return nn.Sequential(*layers).eval()


def mlp_from_state_dict(state: dict) -> nn.Sequential:
    """A ReLU MLP with tanh output from a state dict's Linear weights and biases in order (sizes from shapes)."""
    weights = [(k, v) for k, v in state.items() if k.endswith("weight") and getattr(v, "dim", lambda: 0)() == 2]
    if not weights:
        raise ValueError("actor state dict holds no 2-D weight tensors; expected the Linear layers of an MLP")
    layers: list[nn.Module] = []
    for i, (key, w) in enumerate(weights):
        if i and w.shape[1] != weights[i - 1][1].shape[0]:
            raise ValueError(f"actor state dict: {key} takes {w.shape[1]} inputs but the layer before gives "
                             f"{weights[i - 1][1].shape[0]}; expected a chain of Linear layers")
        bias = state.get(key[: -len("weight")] + "bias")
        linear = nn.Linear(w.shape[1], w.shape[0], bias=bias is not None)
        with torch.no_grad():
            linear.weight.copy_(w)
            if bias is not None:
                linear.bias.copy_(bias)
        layers += [linear, nn.ReLU() if i < len(weights) - 1 else nn.Tanh()]
    return nn.Sequential(*layers).eval()


def load_actor(path: str | Path) -> nn.Module:
    """``actor=``: a torch-saved ``nn.Module``, a state dict (optionally under ``state_dict``) of a ReLU MLP, a
    tri-fold phase checkpoint (``<run dir>/phases/<n>_<phase>.pt``: its actor), or an off-policy car checkpoint /
    run folder (SAC, TD3, DDPG: its deployed policy, observation statistics folded in)."""
    from nrnh_torchrl.export.policy import load_policy

    path = Path(path).expanduser()
    if path.is_dir():
        return _policy_module(load_policy(path))
    if not path.is_file():
        raise CheckpointError(f"actor={path}: no such file or run folder")
    try:
        obj = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:  # noqa: BLE001
        raise CheckpointError(f"actor {path} is truncated or corrupt ({type(exc).__name__}: {exc})") from exc
    if isinstance(obj, nn.Module):
        return obj.eval()
    if isinstance(obj, dict) and "learner" in obj and "config" in obj:
        return _policy_module(load_policy(path))
    if isinstance(obj, dict) and isinstance(obj.get("nets"), dict):  # a tri-fold phase checkpoint
        obj = obj["nets"]["actor"]
    if isinstance(obj, dict):
        try:
            return mlp_from_state_dict(obj.get("state_dict", obj))
        except ValueError as exc:
            raise CheckpointError(f"actor {path}: {exc}") from exc
    raise CheckpointError(f"actor {path} holds {type(obj).__name__}; expected an nn.Module or a state dict")


def _policy_module(policy: object) -> nn.Module:
    policy.close()
    return policy.module


def check_actor(actor: nn.Module) -> int:
    """The actor must map [B, 6] (or [B, 10] with the previous action) → [B, 1]; returns its input width, or raises
    ValueError naming what it did instead."""
    errors = []
    for n_in in (ACTOR_INPUTS, ACTOR_INPUTS + PREVIOUS_ACTION):
        try:
            with torch.no_grad():
                out = actor(torch.zeros(1, n_in))
        except Exception as exc:  # noqa: BLE001
            errors.append(f"{type(exc).__name__}: {exc}")
            continue
        if not isinstance(out, torch.Tensor) or out.numel() != 1:
            raise ValueError(f"the car actor must return one action value per input; it returned "
                             f"{tuple(out.shape) if isinstance(out, torch.Tensor) else type(out).__name__}")
        return n_in
    raise ValueError(f"the car actor does not take {ACTOR_INPUTS} floats [distance, collision-case vector (5)] nor "
                     f"{ACTOR_INPUTS + PREVIOUS_ACTION} [..., previous action (4)]: {errors[0]}")


def load_perception(path: str | Path) -> tuple[nn.Module, dict]:
    """A perception weights file (``cnn1.pt`` / ``cnn2.pt``) or CheckpointError naming it."""
    path = Path(path).expanduser()
    if not path.is_file():
        raise CheckpointError(f"perception weights {path} do not exist")
    try:
        return load_model(path)
    except Exception as exc:  # noqa: BLE001  (truncated zip, bad pickle, wrong format, shape mismatch)
        raise CheckpointError(f"perception weights {path} are truncated, corrupt or not a perception record "
                              f"({type(exc).__name__}: {exc})") from exc


def area_matrix(n_in: int, n_out: int) -> torch.Tensor:
    """(n_out, n_in) averaging matrix of adaptive average pooling (``interpolate(mode="area")``) along one axis."""
    m = torch.zeros(n_out, n_in)
    for i in range(n_out):
        start, end = (i * n_in) // n_out, -((-(i + 1) * n_in) // n_out)
        m[i, start:end] = 1.0 / (end - start)
    return m


class AreaResize(nn.Module):
    """``interpolate(mode="area")`` to ``size`` as two matrix products: ONNX has no adaptive pooling for sizes that
    do not divide the input, so images are resized this way only then (otherwise the training code's own op)."""

    def __init__(self, in_size: Sequence[int], size: Sequence[int]) -> None:
        super().__init__()
        (h, w), (oh, ow) = in_size, size
        self.register_buffer("rows", area_matrix(int(h), int(oh)), persistent=False)
        self.register_buffer("cols", area_matrix(int(w), int(ow)).T.contiguous(), persistent=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.rows @ x @ self.cols


def _needs_matrix(in_size: Sequence[int], size: Sequence[int] | None) -> bool:
    return size is not None and any(int(a) % int(b) for a, b in zip(in_size, size))


class CarDecision(nn.Module):
    """Views [3, H, W] (uint8 or float in [0, 1]) and distance [1] → action [1] and collision-case vector [5]."""

    def __init__(self, cnn2: nn.Module, actor: nn.Module, size: Sequence[int] = (150, 150),
                 vector: str = "onehot", view_size: Sequence[int] = (150, 150), previous_action: bool = False) -> None:
        super().__init__()
        self.previous_action = previous_action
        if vector not in VECTOR_MODES:
            raise ValueError(f"vector={vector!r} is invalid; allowed: {', '.join(VECTOR_MODES)}")
        self.cnn2, self.actor = cnn2.eval(), actor.eval()
        self.size, self.vector = tuple(int(s) for s in size), vector
        self.view_size = tuple(int(s) for s in view_size)
        o_co = (self.view_size[0], 3 * self.view_size[1])
        self.resize = AreaResize(o_co, self.size) if _needs_matrix(o_co, self.size) else None
        self.register_buffer("classes", torch.arange(N_CASES - 1), persistent=False)

    def o_co(self, views: torch.Tensor) -> torch.Tensor:
        if self.resize is None:
            return concat_views(views, self.size)
        return self.resize(concat_views(views, None))

    def forward(self, views: torch.Tensor, distance: torch.Tensor,
                previous: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """``previous`` (one-hot of the previous macro action, [4]) is read only by a ``previous_action`` actor."""
        probs = torch.softmax(self.cnn2(self.o_co(views).unsqueeze(0)), dim=-1)
        if self.vector == "onehot":
            probs = (self.classes == probs.argmax(dim=-1, keepdim=True)).to(probs.dtype)
        case = torch.cat([torch.zeros_like(probs[:, :1]), probs], dim=-1)  # entry 0: free ahead (not when blocked)
        parts = [distance.reshape(1, 1).to(case.dtype), case]
        if self.previous_action:
            parts.append(previous.reshape(1, PREVIOUS_ACTION).to(case.dtype))
        action = self.actor(torch.cat(parts, dim=-1))
        return action.reshape(-1), case.reshape(-1)


class TargetViews(nn.Module):
    """CNN1 on each of the three views: [3, H, W] → target probability per view [3] (success when ≥ 0.5)."""

    def __init__(self, cnn1: nn.Module, input_size: Sequence[int] | None = None,
                 view_size: Sequence[int] = (150, 150)) -> None:
        super().__init__()
        self.cnn1 = cnn1.eval()
        self.input_size = None if input_size is None else tuple(int(s) for s in input_size)
        view_size = tuple(int(s) for s in view_size)
        self.resize = AreaResize(view_size, self.input_size) if _needs_matrix(view_size, self.input_size) else None

    def forward(self, views: torch.Tensor) -> torch.Tensor:
        x = single_views(views, self.input_size) if self.resize is None else self.resize(single_views(views))
        return torch.softmax(self.cnn1(x), dim=-1)[:, 1]


def real_car_inputs(n: int, seed: int, layout: str = "car_static_a", image_size: Sequence[int] = (150, 150),
                    n_in: int = ACTOR_INPUTS) -> list[dict[str, torch.Tensor]]:
    """``n`` decisions' sensor readings from the car env with random macro actions, views taken on every step;
    ``vector`` is the actor's input ([distance, case], then the previous action's one-hot for a 10-input actor)."""
    from envs.car.search import CarSearchEnv

    observation = ["ultrasonic", "collision_case"] + (["last_action"] if n_in > ACTOR_INPUTS else [])
    env = CarSearchEnv(layout=layout, camera_trigger="always", success_source="external",
                       image_size=tuple(image_size), observation=observation)
    rng = np.random.default_rng(seed)
    out = []
    try:
        obs, _ = env.reset(seed=seed)
        while len(out) < n:
            out.append({"views": torch.from_numpy(obs["views"].copy()),
                        "vector": torch.from_numpy(obs["observation"][:n_in].copy())})
            obs, _, terminated, truncated, _ = env.step(int(rng.integers(env.action_space.n)))
            if terminated or truncated:
                obs, _ = env.reset(seed=int(rng.integers(2**31)))
    finally:
        env.close()
    return out


def car_graphs(cnn2: nn.Module, actor: nn.Module, cnn1: nn.Module | None, cnn1_size: Sequence[int] | None,
               view_size: Sequence[int], real: list[dict[str, torch.Tensor]], seed: int,
               vector: str = "onehot") -> dict[str, Graph]:
    """The Graphs of the car: ``car_decision``, ``car_actor``, ``cnn2`` and (with CNN1) ``cnn1`` / ``car_target``."""
    gen = torch.Generator().manual_seed(seed)
    h, w = (int(s) for s in view_size)
    size = tuple(getattr(cnn2, "input_size", (150, 150)))
    views = [torch.randint(0, 256, (3, h, w), generator=gen, dtype=torch.uint8) for _ in range(4)]
    dists = [0.02 + 0.23 * torch.rand(1, generator=gen) for _ in range(4)]
    case = torch.zeros(8, N_CASES)
    case[torch.arange(8), torch.randint(0, N_CASES, (8,), generator=gen)] = 1.0
    n_in = check_actor(actor)
    previous = torch.zeros(8, PREVIOUS_ACTION)
    previous[torch.arange(8), torch.randint(0, PREVIOUS_ACTION, (8,), generator=gen)] = 1.0
    extra = [previous] if n_in > ACTOR_INPUTS else []
    actor_in = torch.cat([4.0 * torch.rand(8, 1, generator=gen), case, *extra], dim=-1)
    o_co = torch.rand(4, 1, *size, generator=gen)
    decision = CarDecision(cnn2, actor, size, vector, (h, w), previous_action=bool(extra))
    if extra:
        names = ("views", "distance", "previous_action")
        samples = [(v, d, previous[i]) for i, (v, d) in enumerate(zip(views, dists, strict=True))]
        real_samples = [(r["views"], r["vector"][:1], r["vector"][ACTOR_INPUTS:]) for r in real]
    else:
        names = ("views", "distance")
        samples = list(zip(views, dists, strict=True))
        real_samples = [(r["views"], r["vector"][:1]) for r in real]
    graphs = {
        "car_decision": Graph("car_decision", decision, names, ("action", "collision_case"), samples[0], samples,
                              real_samples),
        "car_actor": Graph("car_actor", actor, ("actor_input",), ("action",), (actor_in[:1],), [(actor_in,)],
                           [(torch.stack([r["vector"] for r in real]),)] if real else [], batch_axis=True),
        "cnn2": Graph("cnn2", cnn2, ("o_co",), ("logits",), (o_co[:1],), [(o_co,)],
                      [(torch.stack([concat_views(r["views"], size) for r in real]),)] if real else [],
                      batch_axis=True, logits=True),
    }
    if cnn1 is not None:
        cs = tuple(cnn1_size or (h, w))
        one = torch.rand(4, 1, *cs, generator=gen)
        real_views = [single_views(r["views"], cs) for r in real]
        graphs["cnn1"] = Graph("cnn1", cnn1, ("view",), ("logits",), (one[:1],), [(one,)],
                               [(torch.cat(real_views),)] if real else [], batch_axis=True, logits=True)
        graphs["car_target"] = Graph("car_target", TargetViews(cnn1, cs, (h, w)), ("views",), ("p_target",),
                                     (views[0],), [(v,) for v in views], [(r["views"],) for r in real])
    return graphs
