"""Wall-clock to a trained agent: training seconds until a fresh evaluation reaches a success rate, ours against SB3.

Both contestants train SAC on the same SphereNav env, reward, network sizes, discount, n-step return, replay,
batch, learning rates, updates per frame and random warm-up, composed from one preset of ours (default
``+experiment=stage1_best``, SphereNav curriculum stage 1). Every ``--every`` frames the clock stops and the agent
is evaluated with deterministic actions on the same ``--episodes`` episodes for both (the gymnasium env reset from
the preset's evaluation seed, ``nrnh_torchrl.evaluation.direct.run_direct_episodes``); the first evaluation at or
above ``--target`` ends the run. Reported per seed: the frames and the training seconds (evaluation excluded) to
that point, and the ratio of the median seconds, ours / SB3. A run that does not reach the target within
``--max-frames`` counts with its full time, marked ``>``: a lower bound.

    python benchmarks/time_to_success.py [--seeds 1 2 3] [--target 0.9] [--every 12500] [--episodes 50]
                                         [--max-frames 150000] [--preset stage1_best] [--only ours|sb3]

SB3 (``pip install -e .[bench]``) sees its observations through ``VecNormalize`` (observations only, frozen for
evaluation), as ours sees them through its running normalisation. Several core-hours at the defaults: each
contestant trains 75k-150k frames per seed.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

CONF = Path(__file__).resolve().parents[1] / "conf"


@dataclass
class Result:
    contestant: str
    seed: int
    frames: int
    seconds: float
    success_rate: float
    reached: bool

    def cell(self) -> str:
        mark = "" if self.reached else ">"
        return f"{mark}{self.seconds:.0f} s ({mark}{self.frames} frames, SR {self.success_rate:.2f})"


def preset_config(preset: str, seed: int, max_frames: int, every: int, episodes: int) -> dict:
    overrides = [f"+experiment={preset}", f"seed={seed}", "logger=csv", f"train.total_frames={max_frames + 1}",
                 f"eval.every_frames={every}", f"eval.episodes={episodes}", "train.progress_bar=false",
                 f"train.checkpoint_every_frames={10 * max_frames}"]
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose(config_name="train", overrides=overrides)
    plain = OmegaConf.to_container(cfg, resolve=True)
    if plain["algo"]["name"] != "sac":
        raise SystemExit(f"error: --preset {preset} trains algo={plain['algo']['name']}; this race is SAC only")
    return plain


def eval_seed(plain: dict) -> int:
    return int(plain["seed"]) + int(plain["eval"]["seed_offset"])


class Clock:
    """Training seconds: wall-clock since start, less the time spent in evaluations."""

    def __init__(self) -> None:
        self.t0, self.paused = time.perf_counter(), 0.0

    def timed_eval(self, evaluate: Callable[[], float]) -> tuple[float, float]:
        """(success rate, training seconds at the evaluation)."""
        t = time.perf_counter()
        seconds = t - self.t0 - self.paused
        sr = evaluate()
        self.paused += time.perf_counter() - t
        return sr, seconds


def first_hit(contestant: str, seed: int, marks: Sequence[tuple[int, float, float]], target: float,
              frames: int, seconds: float) -> Result:
    """The first evaluation (frames, training seconds, SR) at or above ``target``; else the whole run, censored."""
    hit = next((m for m in marks if m[2] >= target), None)
    if hit is None:
        return Result(contestant, seed, frames, seconds, marks[-1][2] if marks else math.nan, False)
    return Result(contestant, seed, hit[0], hit[1], hit[2], True)


def run_ours(plain: dict, target: float) -> Result:
    from nrnh_torchrl.algorithms import build_algorithm
    from nrnh_torchrl.core.envs import make_env, reward_term_names
    from nrnh_torchrl.core.offpolicy import OffPolicyPhase
    from nrnh_torchrl.core.run_logger import MetricLogger

    env_cfg, reward_cfg, seed = plain["env"], plain.get("reward"), int(plain["seed"])
    train_env = make_env(env_cfg, reward_cfg, seed, plain["obs_norm"])
    eval_env = make_env(env_cfg, reward_cfg, seed + 1, plain["obs_norm"], frozen_norm=True)
    parts = build_algorithm(plain["algo"], train_env)
    clock, marks = Clock(), []
    with tempfile.TemporaryDirectory() as tmp:
        phase = OffPolicyPhase(plain, Path(tmp), train_env, eval_env, parts, MetricLogger(None),
                               reward_term_names(train_env),
                               stop_fn=lambda history, frames: history[-1]["success_rate"] >= target,
                               env_factory=partial(make_env, env_cfg, reward_cfg, seed, plain["obs_norm"]))
        evaluate = phase.evaluate

        def timed(episodes: int) -> dict:
            out: dict = {}

            def sr() -> float:
                out.update(evaluate(episodes))
                return float(out["success_rate"])

            rate, seconds = clock.timed_eval(sr)
            marks.append((phase.progress.frames, seconds, rate))
            return out

        phase.evaluate = timed
        clock.t0 = time.perf_counter()
        phase.run(final_eval=False)
        end = time.perf_counter() - clock.t0 - clock.paused
    train_env.close()
    eval_env.close()
    return first_hit("ours", seed, marks, target, phase.progress.frames, end)


def run_sb3(plain: dict, target: float, max_frames: int, every: int, episodes: int) -> Result:
    import gymnasium as gym
    import stable_baselines3 as sb3
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    from nrnh_torchrl.core.envs import gym_kwargs
    from nrnh_torchrl.evaluation.direct import run_direct_episodes
    from nrnh_torchrl.evaluation.metrics import summarize

    algo, seed = plain["algo"], int(plain["seed"])
    kwargs = gym_kwargs(plain["env"], plain.get("reward"))
    make = partial(gym.make, plain["env"]["id"], disable_env_checker=True, **kwargs)
    venv = VecNormalize(DummyVecEnv([make]), norm_obs=True, norm_reward=False, gamma=float(algo["gamma"]))
    eval_env = make()
    width = list(algo["hidden_sizes"])
    utd = float(plain["train"]["utd_ratio"])
    if utd != int(utd):
        raise SystemExit(f"error: train.utd_ratio={utd} is not a whole number; SB3 takes whole gradient_steps")
    model = sb3.SAC("MlpPolicy", venv, learning_rate=float(algo["actor_lr"]), buffer_size=int(algo["buffer_size"]),
                    learning_starts=int(plain["train"]["init_random_frames"]), batch_size=int(algo["batch_size"]),
                    tau=float(algo["tau"]), gamma=float(algo["gamma"]), train_freq=1, gradient_steps=int(utd),
                    n_steps=int(algo.get("n_step", 1)), seed=seed, policy_kwargs={"net_arch": width},
                    device="cpu", verbose=0)
    clock, marks = Clock(), []

    def policy(obs):
        return model.predict(venv.normalize_obs(obs), deterministic=True)[0]

    def sr() -> float:
        eps = run_direct_episodes(eval_env, policy, episodes, eval_seed(plain))
        return float(summarize(eps)["success_rate"])

    class Evaluate(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps % every:
                return True
            rate, seconds = clock.timed_eval(sr)
            marks.append((self.num_timesteps, seconds, rate))
            return rate < target

    clock.t0 = time.perf_counter()
    model.learn(max_frames, callback=Evaluate())
    end = time.perf_counter() - clock.t0 - clock.paused
    venv.close()
    eval_env.close()
    return first_hit("sb3", seed, marks, target, max_frames, end)


def report(results: Sequence[Result], target: float) -> None:
    print(f"\nTraining seconds (evaluation excluded) to a fresh evaluation with SR >= {target}; "
          f"load average {os.getloadavg()[0]:.2f}")
    seeds = sorted({r.seed for r in results})
    names = [c for c in ("ours", "sb3") if any(r.contestant == c for r in results)]
    print("| seed | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for s in seeds:
        cells = [next((r.cell() for r in results if r.contestant == c and r.seed == s), "–") for c in names]
        print(f"| {s} | " + " | ".join(cells) + " |")
    medians = {c: statistics.median(r.seconds for r in results if r.contestant == c) for c in names}
    print("| median | " + " | ".join(f"{medians[c]:.0f} s" for c in names) + " |")
    if len(names) == 2:
        censored = any(not r.reached for r in results)
        print(f"ours / SB3, median seconds: {medians['ours'] / medians['sb3']:.2f}"
              + (" (a run marked > did not reach the target: its time is a lower bound)" if censored else ""))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="stage1_best", help="an experiment preset training SAC")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--target", type=float, default=0.9)
    ap.add_argument("--every", type=int, default=12500, help="frames between evaluations")
    ap.add_argument("--episodes", type=int, default=50, help="episodes per evaluation")
    ap.add_argument("--max-frames", type=int, default=150000)
    ap.add_argument("--only", choices=("ours", "sb3"), default=None)
    args = ap.parse_args()
    for name, value, low in (("--every", args.every, 1), ("--episodes", args.episodes, 1),
                             ("--max-frames", args.max_frames, args.every)):
        if value < low:
            ap.error(f"{name}={value} is below {low}")
    if not 0.0 < args.target <= 1.0:
        ap.error(f"--target={args.target} is outside (0, 1]")
    results = []
    for seed in args.seeds:
        plain = preset_config(args.preset, seed, args.max_frames, args.every, args.episodes)
        if args.only in (None, "ours"):
            results.append(run_ours(plain, args.target))
            print(f"ours seed {seed}: {results[-1].cell()}", flush=True)
        if args.only in (None, "sb3"):
            results.append(run_sb3(plain, args.target, args.max_frames, args.every, args.episodes))
            print(f"sb3 seed {seed}: {results[-1].cell()}", flush=True)
    report(results, args.target)


if __name__ == "__main__":
    main()
