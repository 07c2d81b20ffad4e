"""Training-env step through TorchRL: LeanVecNorm against torchrl's VecNormV2, and both against the bare env.

The training loop steps ``make_env``'s TransformedEnv (GymWrapper, info reader, StepCounter, InitTracker,
DoubleToFloat, RewardSum, the raw-observation copy and the running normaliser), not the gymnasium env; this
prints what that stack costs per step on SphereNav stage 1 with each normaliser, beside the gymnasium env's own
``step``. Same actions, repeats interleaved.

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
from torchrl.envs import TransformedEnv

from nrnh_torchrl.core.envs import make_env

CONF = Path(__file__).resolve().parents[1] / "conf"


def stage1_env(lean: bool) -> TransformedEnv:
    env = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    reward = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "spherenav_curriculum.yaml"))
    obs_norm = OmegaConf.to_container(OmegaConf.load(CONF / "train.yaml"))["obs_norm"]
    return make_env(env, reward, 0, obs_norm, lean_norm=lean)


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
    envs = {"lean": stage1_env(True), "stock": stage1_env(False)}
    times: dict[str, list[float]] = {"lean": [], "stock": [], "gym": []}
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
    print(f"\nstock / lean: {med['stock'] / med['lean']:.2f}×; TorchRL overhead per step: "
          f"{med['stock'] - med['gym']:.0f} → {med['lean'] - med['gym']:.0f} µs")
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")
    for env in envs.values():
        env.close()


if __name__ == "__main__":
    main()
