"""Evaluation and Table 4's reaction delay for the tri-fold phases (deterministic actor, separate seeds)."""

from __future__ import annotations

import statistics
import time

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import CatTensors, EnvBase, TransformedEnv
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.evaluation.metrics import Episode, summarize
from nrnh_torchrl.evaluation.rollout import MAX_EVAL_STEPS, map_episodes
from nrnh_torchrl.nrnh.transforms import CollisionCaseEncoder, ConcatViews

PERCEPTION_STEPS = (ConcatViews, CollisionCaseEncoder, CatTensors)


def car_episode(td: TensorDictBase) -> Episode:
    """One finished car episode. The car never stops on a collision, so a failure is a timeout; ``collisions``
    counts the steps that ended blocked or touching (eq. 11's −1 cases)."""
    nxt = td["next"]
    success = bool(nxt["success"][-1]) if "success" in nxt.keys() else False
    collisions = int(nxt["collision"].sum()) if "collision" in nxt.keys() else 0
    return Episode(ret=float(nxt["reward"].sum()), length=int(td.shape[0]),
                   outcome="success" if success else "timeout", terms={"collisions": float(collisions)})


def evaluate_car(env: EnvBase, policy: TensorDictModuleBase, episodes: int, seed: int,
                 outcomes: bool = False) -> dict:
    """``episodes`` deterministic episodes from ``seed`` (random starts, so they differ), summarised; with
    ``outcomes`` also each episode's outcome in order."""

    def play(e: EnvBase) -> Episode:
        return car_episode(e.rollout(MAX_EVAL_STEPS, policy=policy, break_when_any_done=True,
                                     auto_cast_to_device=False))

    eps = map_episodes(env, episodes, seed, play)
    out = summarize(eps)
    out.pop("mean_reward_terms", None)
    out["mean_collisions"] = statistics.fmean(e.terms["collisions"] for e in eps) if eps else 0.0
    if outcomes:
        out["outcomes"] = [e.outcome for e in eps]
    return out


def _perception(env: EnvBase) -> list:
    if not isinstance(env, TransformedEnv):
        return []
    return [t for t in env.transform if isinstance(t, PERCEPTION_STEPS)]


@torch.no_grad()
def reaction_delay_ms(env: EnvBase, policy: TensorDictModuleBase, seed: int, decisions: int = 50,
                      max_steps: int = 300) -> float | None:
    """Median ms from the three views to the action (O_co → CNN2 → state → actor) on a blocked state.

    The car drives straight ahead until it is blocked (whatever the policy would do, so every phase is timed on
    the same kind of state), then the perception steps and the policy are timed ``decisions`` times. Rendering
    is the simulator's part and is left out; without CNN2 in the loop this is the actor alone. None if no
    blocked state turned up within ``max_steps`` steps.
    """
    steps = _perception(env)
    raw = env.base_env.observation_spec["observation"].shape[-1]  # the env's vector, before CNN2's case is added
    env.set_seed(seed)
    td = env.reset()
    ahead = -1.0 if env.action_spec.domain != "discrete" else 0  # the first macro action: forward
    for _ in range(max_steps):
        if bool(td.get("front_blocked", torch.tensor(True))):
            break
        td.set("action", torch.full(env.action_spec.shape, ahead, dtype=env.action_spec.dtype))
        td = env.step_and_maybe_reset(td)[1]
    else:
        return None
    times = []
    with set_exploration_type(ExplorationType.DETERMINISTIC):
        for _ in range(decisions):
            x = td.clone()
            if steps:
                x["observation"] = x["observation"][..., :raw]
            t0 = time.perf_counter()
            for t in steps:
                x = t._call(x)
            policy(x)
            times.append(time.perf_counter() - t0)
    return 1000.0 * statistics.median(times)
