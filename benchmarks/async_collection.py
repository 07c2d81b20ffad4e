"""End-to-end training frames/s at UTD 1: each ``train.collector`` mode against the single-process loop.

Runs the real off-policy phase (``nrnh_torchrl.core.runners.run_offpolicy``'s parts) on SphereNav stage 1 with
``train.collector=sync`` and each mode of ``--collectors`` (default ``async``: torchrl's ``AsyncCollector``, one
worker process), alternating, and prints the steady-state frames/s of each and its ratio to ``sync``. Steady
state = from the first collected batch to the last, so the spawn of the worker processes (printed separately) and
the random warm-up frames are not counted. One learner thread unless ``--threads`` lists more: each count runs in
sync and async mode, and the ratios are taken against the one-thread single-process loop (what ``threads=auto``
runs).

    python benchmarks/async_collection.py [--algo sac] [--frames 1500] [--repeats 2] [--fast-losses] [--width 256]
                                          [--threads 1 2] [--collectors async multi_sync multi_async] [--sb3]

``--sb3`` (``pip install -e .[bench]``; SAC only) adds two outside contestants on the same gymnasium env, reward,
sizes and warm-up, timed the same way (from the first frame after the warm-up to the last): Stable-Baselines3's
SAC on the bare env, and the published thesis code's setup, SB3's SAC behind ``VecNormalize`` (observations only)
on the env with the published code's switches on (``legacy_ground_contact_collision``, ``legacy_lidar_fraction``).

The smaller the networks (``--width``), the larger collection's share of a frame, and the more there is to overlap.
``--stock-norm`` adds a third contestant: the single-process loop with torchrl's own VecNormV2 in the training
env instead of LeanVecNorm (``nrnh_torchrl/core/running_norm.py``), which shows what that change buys end to end.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import tempfile
import time
from functools import partial
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.collectors import PROCESS_MODES
from nrnh_torchrl.core.envs import make_env, reward_term_names
from nrnh_torchrl.core.offpolicy import OffPolicyPhase
from nrnh_torchrl.core.run_logger import MetricLogger

CONF = Path(__file__).resolve().parents[1] / "conf"
SB3, SB3_PUBLISHED = "SB3 SAC", "SB3 SAC, published code's setup"


def plain_config(algo: str, frames: int, warmup: int, collector: str, fast_losses: bool = False,
                 width: int = 256) -> dict:
    from omegaconf import OmegaConf

    overrides = [f"algo={algo}", "env=spherenav_stage1", "reward=spherenav_curriculum", "logger=csv",
                 f"train.total_frames={frames}", "train.frames_per_batch=50", f"train.init_random_frames={warmup}",
                 "train.utd_ratio=1.0", f"train.checkpoint_every_frames={10 * frames}", "train.progress_bar=false",
                 f"eval.every_frames={10 * frames}", "eval.episodes=1", f"train.collector={collector}",
                 f"algo.fast_losses={fast_losses}", f"algo.hidden_sizes=[{width},{width}]"]
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose(config_name="train", overrides=overrides)
    return OmegaConf.to_container(cfg, resolve=True)


def run_once(algo: str, frames: int, warmup: int, collector: str,
             fast_losses: bool = False, width: int = 256,
             lean_norm: bool = True) -> tuple[float, float, float]:
    """(steady-state frames/s after the warm-up, seconds until the first batch arrived, share of the steady state
    the main process spent in learner updates: the rest is collection in sync mode, waiting and hand-over in
    the process modes)."""
    plain = plain_config(algo, frames, warmup, collector, fast_losses, width)
    env_cfg, reward_cfg, seed = plain["env"], plain.get("reward"), int(plain["seed"])
    train_env = make_env(env_cfg, reward_cfg, seed, plain["obs_norm"], lean_norm=lean_norm)
    eval_env = make_env(env_cfg, reward_cfg, seed + 1, plain["obs_norm"], frozen_norm=True)
    parts = build_algorithm(plain["algo"], train_env)
    stamps: list[tuple[float, int]] = []
    with tempfile.TemporaryDirectory() as tmp:
        phase = OffPolicyPhase(plain, Path(tmp), train_env, eval_env, parts, MetricLogger(None),
                               reward_term_names(train_env),
                               env_factory=partial(make_env, env_cfg, reward_cfg, seed, plain["obs_norm"],
                                                   lean_norm=lean_norm))
        record = phase._record_episodes

        def stamped(episodes: list) -> None:  # called once per collected batch, before its updates
            stamps.append((time.perf_counter(), phase.progress.frames))
            record(episodes)

        phase._record_episodes = stamped
        update, spent = phase.learner.update, []

        def timed(*args, **kwargs) -> dict:
            t = time.perf_counter()
            out = update(*args, **kwargs)
            spent.append((t, time.perf_counter() - t))
            return out

        phase.learner.update = timed
        t0 = time.perf_counter()
        phase.run(final_eval=False)
    train_env.close()
    eval_env.close()
    # from the batch that ended the random warm-up to the arrival of the last one: every batch in between carries
    # 50 updates, and the run's end (the final checkpoint, joining the collection process) is not counted
    start = next(i for i, (_, f) in enumerate(stamps) if f >= warmup)
    (t_start, f_start), (t_last, f_last) = stamps[start], stamps[-1]
    learning = sum(d for t, d in spent if t_start <= t < t_last)
    return (f_last - f_start) / (t_last - t_start), stamps[0][0] - t0, learning / (t_last - t_start)


def run_sb3(frames: int, warmup: int, width: int, published_setup: bool) -> tuple[float, float, float]:
    """(steady-state frames/s after the warm-up, seconds to the first step, nan) of SB3's SAC on the run's env."""
    import gymnasium as gym
    import stable_baselines3 as sb3
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from nrnh_torchrl.core.envs import gym_kwargs

    plain = plain_config("sac", frames, warmup, "sync", True, width)
    kwargs = gym_kwargs(plain["env"], plain.get("reward"))
    if published_setup:
        kwargs |= {"legacy_ground_contact_collision": True, "legacy_lidar_fraction": True}
    algo = plain["algo"]
    venv = DummyVecEnv([lambda: gym.make(plain["env"]["id"], disable_env_checker=True, **kwargs)])
    if published_setup:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=False)
    stamps: list[tuple[float, int]] = []

    class Stamp(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps % 50 == 0:
                stamps.append((time.perf_counter(), self.num_timesteps))
            return True

    model = sb3.SAC("MlpPolicy", venv, learning_rate=float(algo["actor_lr"]), buffer_size=int(algo["buffer_size"]),
                    learning_starts=warmup, batch_size=int(algo["batch_size"]), tau=float(algo["tau"]),
                    gamma=float(algo["gamma"]), train_freq=1, gradient_steps=1, seed=int(plain["seed"]),
                    policy_kwargs={"net_arch": [width, width]}, device="cpu", verbose=0)
    t0 = time.perf_counter()
    model.learn(frames, callback=Stamp())
    venv.close()
    start = next(i for i, (_, f) in enumerate(stamps) if f >= warmup)
    (t_start, f_start), (t_last, f_last) = stamps[start], stamps[-1]
    return (f_last - f_start) / (t_last - t_start), stamps[0][0] - t0, float("nan")


def ceilings(sync_fps: float, sync_share: float, async_fps: float, async_share: float) -> dict[str, float]:
    """What two processes could reach at most, from the measured shares of a frame spent in updates.

    With collection on one core and updates on the other, a frame cannot take less than the longer of the two,
    so async / sync ≤ T / max(U, T − U), where T is a one-process frame and U its time in updates. Updates also
    ran slower beside the collection process (the other core busy), which lowers the ceiling to T / U_async
    even if the main process did nothing else.
    """
    frame, update = 1.0 / sync_fps, sync_share / sync_fps
    update_async = async_share / async_fps
    return {"ms_frame": 1e3 * frame, "ms_update": 1e3 * update, "ms_update_async": 1e3 * update_async,
            "slowdown": update_async / update, "overlap": frame / max(update, frame - update),
            "with_slowdown": frame / max(update_async, frame - update)}


def print_ceilings(sync_fps: float, sync_share: float, async_fps: float, async_share: float) -> None:
    c = ceilings(sync_fps, sync_share, async_fps, async_share)
    print(f"one-process frame {c['ms_frame']:.2f} ms, of it in updates {c['ms_update']:.2f} ms; an update's time per "
          f"frame in async mode {c['ms_update_async']:.2f} ms ({c['slowdown']:.2f}x)")
    print(f"ceiling of async / sync: {c['overlap']:.2f} with perfect overlap at one-process update speed, "
          f"{c['with_slowdown']:.2f} at the update speed measured in async mode")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--algo", default="sac")
    ap.add_argument("--frames", type=int, default=1500)
    ap.add_argument("--warmup", type=int, default=300, help="random frames before updates start")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--fast-losses", action="store_true", help="algo.fast_losses=true (a faster learner)")
    ap.add_argument("--width", type=int, default=256, help="hidden width of actor and critics (two layers)")
    ap.add_argument("--stock-norm", action="store_true", help="also the single-process loop with torchrl's VecNormV2")
    ap.add_argument("--threads", type=int, nargs="+", default=[1], help="learner (main-process) thread counts")
    ap.add_argument("--collectors", nargs="+", default=["async"], choices=list(PROCESS_MODES),
                    help="process collectors to race against sync")
    ap.add_argument("--sb3", action="store_true", help="also SB3's SAC, bare and in the published code's setup")
    args = ap.parse_args()
    if args.sb3 and args.algo != "sac":
        ap.error(f"--sb3 races SB3's SAC; --algo {args.algo} is not sac")
    if any(t < 1 for t in args.threads):
        ap.error(f"--threads {args.threads}: every thread count must be an integer >= 1")
    print(f"load average (1, 5, 15 min) at start: {os.getloadavg()}; {os.cpu_count()} CPUs")
    # (collector, lean normaliser, learner threads) per contestant
    modes = {"sync": ("sync", True, 1)} | {mode: (mode, True, 1) for mode in args.collectors}
    for n in (t for t in args.threads if t != 1):
        modes[f"sync, {n} threads"] = ("sync", True, n)
        modes[f"async, {n} threads"] = ("async", True, n)
    if args.stock_norm:
        modes["sync, torchrl VecNormV2"] = ("sync", False, 1)
    if args.sb3:
        modes[SB3] = ("sb3", True, 1)
        modes[SB3_PUBLISHED] = ("sb3_published", True, 1)
    runs: dict[str, list[tuple[float, float, float]]] = {name: [] for name in modes}
    for _ in range(args.repeats):  # alternating, so drifting load hits all alike
        for name, (collector, lean, threads) in modes.items():
            torch.set_num_threads(threads)
            if collector.startswith("sb3"):
                runs[name].append(run_sb3(args.frames, args.warmup, args.width, collector == "sb3_published"))
                continue
            runs[name].append(run_once(args.algo, args.frames, args.warmup, collector, args.fast_losses, args.width,
                                       lean))
    fps = {m: statistics.median(r[0] for r in v) for m, v in runs.items()}
    first = {m: statistics.median(r[1] for r in v) for m, v in runs.items()}
    learning = {m: statistics.median(r[2] for r in v) for m, v in runs.items()}  # nan for SB3 (not measured)
    losses = "fast losses" if args.fast_losses else "stock losses"
    print(f"\n{args.algo} ({losses}), {args.width} x {args.width}, UTD 1, 50 frames per batch, {args.frames} frames "
          f"({args.warmup} random), repeats {args.repeats} (medians)\n")
    print("| train.collector | frames/s after warm-up | / sync | s to first batch | main process in updates |")
    print("|---|---|---|---|---|")
    for name in modes:
        ratio = fps[name] / fps["sync"]
        share = "—" if math.isnan(learning[name]) else f"{learning[name]:.0%}"
        print(f"| {name} | {fps[name]:.1f} | {ratio:.2f} | {first[name]:.2f} | {share} |")
    if "async" in fps:
        print()
        print_ceilings(fps["sync"], learning["sync"], fps["async"], learning["async"])
    for n in (t for t in args.threads if t != 1):
        print(f"async, {n} learner threads / sync, 1 thread: {fps[f'async, {n} threads'] / fps['sync']:.2f}; "
              f"sync, {n} threads / sync, 1 thread: {fps[f'sync, {n} threads'] / fps['sync']:.2f}")
    if args.stock_norm:
        print(f"LeanVecNorm / VecNormV2 frames/s, sync: {fps['sync'] / fps['sync, torchrl VecNormV2']:.2f}")
    if args.sb3:
        for ours in ("sync", *args.collectors):
            bare, published = fps[ours] / fps[SB3], fps[ours] / fps[SB3_PUBLISHED]
            print(f"{ours} / SB3 SAC: {bare:.2f}; {ours} / the published code's setup: {published:.2f}")
    print(f"load average (1, 5, 15 min) at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
