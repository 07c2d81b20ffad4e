"""Training-env step through TorchRL: LeanVecNorm against torchrl's VecNormV2, and both against the bare env.

The training loop steps ``make_env``'s TransformedEnv (GymWrapper, info reader, StepCounter, InitTracker,
DoubleToFloat, RewardSum, the raw-observation copy and the running normaliser), not the gymnasium env; this
prints what that stack costs per step on SphereNav stage 1 with each normaliser, beside the gymnasium env's own
``step``. Same actions, repeats interleaved. Two more rows split the overhead: the ``GymWrapper`` (with the info
reader) alone, without any transform; and the floor of TorchRL's step machinery, an ``EnvBase`` with the same
specs whose simulator costs nothing (``_step`` hands back preallocated tensors), stepped bare.

    python benchmarks/torchrl_env_step.py [--steps 3000] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import torch
from omegaconf import OmegaConf
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Composite, Unbounded
from torchrl.envs import EnvBase, TransformedEnv

from nrnh_torchrl.core.envs import make_env, wrapped_gym_env

CONF = Path(__file__).resolve().parents[1] / "conf"


def stage1_env(lean: bool) -> TransformedEnv:
    env, reward = stage1_configs()
    obs_norm = OmegaConf.to_container(OmegaConf.load(CONF / "train.yaml"))["obs_norm"]
    return make_env(env, reward, 0, obs_norm, lean_norm=lean)


def stage1_configs() -> tuple[dict, dict]:
    env = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    reward = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "spherenav_curriculum.yaml"))
    return env, reward


class FreeSimulator(EnvBase):
    """TorchRL's step machinery around a simulator that costs nothing: the floor of any TorchRL env."""

    def __init__(self, obs_dim: int, act_dim: int, episode: int = 1800) -> None:
        super().__init__()
        self.observation_spec = Composite(observation=Unbounded((obs_dim,)))
        self.action_spec = Bounded(-1.0, 1.0, (act_dim,))
        self.reward_spec = Unbounded((1,))
        self._obs, self._episode, self._t = torch.zeros(obs_dim), episode, 0

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs: object) -> TensorDictBase:
        self._t = 0
        return TensorDict(observation=self._obs.clone(), done=torch.zeros(1, dtype=torch.bool),
                          terminated=torch.zeros(1, dtype=torch.bool), truncated=torch.zeros(1, dtype=torch.bool))

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        self._t += 1
        end = torch.tensor([self._t >= self._episode])
        return TensorDict(observation=self._obs.clone(), reward=torch.zeros(1), done=end, terminated=end.clone(),
                          truncated=torch.zeros(1, dtype=torch.bool))

    def _set_seed(self, seed: int | None) -> None:
        pass


def torchrl_us(env: TransformedEnv, actions: torch.Tensor) -> float:
    """µs per ``step_and_maybe_reset``, as the collector calls it (resets included)."""
    td = env.reset()
    t0 = time.perf_counter()
    for action in actions:
        td["action"] = action
        _, td = env.step_and_maybe_reset(td)
    return (time.perf_counter() - t0) / len(actions) * 1e6


def gym_us(env: TransformedEnv, actions: torch.Tensor) -> float:
    """µs per step of the gymnasium env inside (resets included)."""
    gym_env = env.base_env._env
    gym_env.reset(seed=0)
    steps = actions.numpy()
    t0 = time.perf_counter()
    for action in steps:
        _, _, terminated, truncated, _ = gym_env.step(action)
        if terminated or truncated:
            gym_env.reset()
    return (time.perf_counter() - t0) / len(steps) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(1)
    print(f"load average (1, 5, 15 min) at start: {os.getloadavg()}; {os.cpu_count()} CPUs")
    torch.manual_seed(0)
    actions = torch.rand(args.steps, 2) * 2 - 1
    env_cfg, reward_cfg = stage1_configs()
    envs = {"lean": stage1_env(True), "stock": stage1_env(False), "wrapper": wrapped_gym_env(env_cfg, reward_cfg, 0),
            "floor": FreeSimulator(31, 2)}
    times: dict[str, list[float]] = {"lean": [], "stock": [], "wrapper": [], "floor": [], "gym": []}
    for _ in range(args.repeats):
        for name, env in envs.items():
            times[name].append(torchrl_us(env, actions))
        times["gym"].append(gym_us(envs["lean"], actions))
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"\nSphereNav stage 1, {args.steps} random-action steps, median of {args.repeats}\n")
    print("| step | µs per step | × gymnasium step |")
    print("|---|---|---|")
    print(f"| gymnasium env alone | {med['gym']:.0f} | 1.00 |")
    print(f"| TorchRL env, torchrl VecNormV2 | {med['stock']:.0f} | {med['stock'] / med['gym']:.2f} |")
    print(f"| TorchRL env, LeanVecNorm | {med['lean']:.0f} | {med['lean'] / med['gym']:.2f} |")
    print(f"| GymWrapper + info reader, no transforms | {med['wrapper']:.0f} | {med['wrapper'] / med['gym']:.2f} |")
    print(f"| TorchRL's step machinery alone (free simulator, no transforms) | {med['floor']:.0f} | "
          f"{med['floor'] / med['gym']:.2f} |")
    print(f"\nstock / lean: {med['stock'] / med['lean']:.2f}×; TorchRL overhead per step: "
          f"{med['stock'] - med['gym']:.0f} → {med['lean'] - med['gym']:.0f} µs; of it the GymWrapper "
          f"{med['wrapper'] - med['gym']:.0f} µs, the transforms {med['lean'] - med['wrapper']:.0f} µs; TorchRL's "
          f"floor {med['floor']:.0f} µs a step")
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")
    for env in envs.values():
        env.close()


if __name__ == "__main__":
    main()
