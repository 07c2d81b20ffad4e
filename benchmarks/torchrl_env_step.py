"""Training-env step through TorchRL: LeanVecNorm against torchrl's VecNormV2, and both against the bare env.

The training loop steps ``make_env``'s TransformedEnv (GymWrapper, info reader, StepCounter, InitTracker,
DoubleToFloat, RewardSum, the raw-observation copy and the running normaliser), not the gymnasium env; this
prints what that stack costs per step on SphereNav stage 1 with each normaliser, beside the gymnasium env's own
``step``. Same actions, repeats interleaved. Two more rows split the overhead: the ``GymWrapper`` (with the info
reader) alone, without any transform; and the floor of TorchRL's step machinery, an ``EnvBase`` with the same
specs whose simulator costs nothing (``_step`` hands back preallocated tensors), stepped bare.

With ``--num-envs N ...`` a second table gives the stack's cost per env step at ``train.num_envs=N``: the lockstep
vector env ``make_env`` builds (one ``GymWrapper`` and one pass of the transforms for all N copies) against torchrl's
``SerialEnv`` of N wrapped envs under the same transforms, each beside the gymnasium step.

    python benchmarks/torchrl_env_step.py [--steps 3000] [--repeats 5] [--num-envs 4 8]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from functools import partial
from pathlib import Path

import torch
from omegaconf import OmegaConf
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Composite, Unbounded
from torchrl.envs import EnvBase, SerialEnv, TransformedEnv

from nrnh_torchrl.core.envs import make_env, wrapped_gym_env

CONF = Path(__file__).resolve().parents[1] / "conf"


def stage1_env(lean: bool, num_envs: int = 1) -> TransformedEnv:
    env, reward = stage1_configs()
    obs_norm = OmegaConf.to_container(OmegaConf.load(CONF / "train.yaml"))["obs_norm"]
    return make_env(env, reward, 0, obs_norm, lean_norm=lean, num_envs=num_envs)


def serial_stage1_env(num_envs: int) -> TransformedEnv:
    """torchrl's ``SerialEnv`` of ``num_envs`` wrapped stage-1 envs under the transforms ``make_env`` gives N copies."""
    env, reward = stage1_configs()
    reference = stage1_env(True, num_envs)
    transform = reference.transform.clone()
    reference.close()
    return TransformedEnv(SerialEnv(num_envs, partial(wrapped_gym_env, env, reward, 0)), transform)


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


def torchrl_us(env: EnvBase, actions: torch.Tensor) -> float:
    """µs per env step through ``step_and_maybe_reset``, as the collector calls it (resets included); a batched
    env takes ``actions`` in rows of its batch size and the time is per copy's step."""
    n = env.batch_size.numel() if env.batch_size else 1
    batches = actions[: len(actions) // n * n].reshape(-1, *env.batch_size, actions.shape[-1])
    td = env.reset()
    t0 = time.perf_counter()
    for action in batches:
        td["action"] = action
        _, td = env.step_and_maybe_reset(td)
    return (time.perf_counter() - t0) / (len(batches) * n) * 1e6


def vector_us(env: TransformedEnv, actions: torch.Tensor) -> float:
    """µs per env step of the gymnasium ``SyncVectorEnv`` inside a batched ``make_env`` env, stepped bare (copies
    whose episode ended reset through ``reset_mask``, as torchrl resets them)."""
    vector = env.base_env._env
    n = vector.num_envs
    batches = actions[: len(actions) // n * n].reshape(-1, n, actions.shape[-1]).numpy()
    vector.reset(seed=0)
    t0 = time.perf_counter()
    for action in batches:
        _, _, terminated, truncated, _ = vector.step(action)
        done = terminated | truncated
        if done.any():
            vector.reset(options={"reset_mask": done})
    return (time.perf_counter() - t0) / (len(batches) * n) * 1e6


def batched_table(num_envs: list[int], actions: torch.Tensor, repeats: int) -> None:
    """Per env step at ``train.num_envs=N``: the lockstep vector env against ``SerialEnv``, beside gymnasium."""
    envs = {n: {"vector": stage1_env(True, n), "serial": serial_stage1_env(n)} for n in num_envs}
    single = stage1_env(True)
    times = {(n, kind): [] for n in num_envs for kind in ("vector", "serial", "bare")}
    gym = []
    for _ in range(repeats):
        gym.append(gym_us(single, actions))
        for n, pair in envs.items():
            for kind, env in pair.items():
                times[n, kind].append(torchrl_us(env, actions))
            times[n, "bare"].append(vector_us(pair["vector"], actions))
    g = statistics.median(gym)
    print(f"\nPer env step at train.num_envs=N ({len(actions)} env steps each, median of {repeats}); gymnasium step "
          f"{g:.0f} µs\n")
    print("| N | lockstep vector env (make_env), µs per env step | × gymnasium step | its SyncVectorEnv alone, µs | "
          "make_env / SyncVectorEnv | torchrl SerialEnv, µs per env step | × gymnasium step | SerialEnv / vector |")
    print("|---|---|---|---|---|---|---|---|")
    for n in num_envs:
        v, s, b = (statistics.median(times[n, kind]) for kind in ("vector", "serial", "bare"))
        print(f"| {n} | {v:.0f} | {v / g:.2f} | {b:.0f} | {v / b:.2f} | {s:.0f} | {s / g:.2f} | {s / v:.2f} |")
    single.close()
    for pair in envs.values():
        for env in pair.values():
            env.close()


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
    ap.add_argument("--num-envs", type=int, nargs="*", default=[], help="also time train.num_envs=N per env step")
    args = ap.parse_args()
    bad = [n for n in args.num_envs if n < 2]
    if bad:
        ap.error(f"--num-envs {bad[0]} is invalid; expected integers >= 2 (N = 1 is the first table)")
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
    for env in envs.values():
        env.close()
    if args.num_envs:
        batched_table(args.num_envs, actions, args.repeats)
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
