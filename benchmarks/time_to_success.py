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
                                         [--sb3-schedule interleaved|batched] [--out results.jsonl]
    python benchmarks/time_to_success.py --report a.jsonl b.jsonl     # one table from runs made apart

``--sb3-schedule batched`` makes SB3 collect ``train.frames_per_batch`` frames and then their updates, as ours does,
for telling how much of a difference in frames comes from the update schedule. ``--out`` appends one JSON line per
finished run (its evaluations included), so the six runs can be split over
processes or machines of one kind and reported together with ``--report``.

SB3 (``pip install -e .[bench]``) sees its observations through ``VecNormalize`` (observations only, frozen for
evaluation), as ours sees them through its running normalisation. Each run trains until its first evaluation at
the target, or ``--max-frames``; the runs are long (tens of thousands of frames of SAC each), so split them over
cores with ``--only`` / ``--seeds`` / ``--out``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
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
    marks: list[tuple[int, float, float]] = field(default_factory=list)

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
        return Result(contestant, seed, frames, seconds, marks[-1][2] if marks else math.nan, False, list(marks))
    return Result(contestant, seed, hit[0], hit[1], hit[2], True, list(marks))


def save(result: Result, path: Path, settings: dict) -> None:
    """Append one finished run, with the settings it ran under and the load it saw, as a JSON line."""
    record = {**asdict(result), **settings, "load_average": os.getloadavg()[0]}
    with path.open("a") as f:
        f.write(json.dumps(record) + "\n")


def load(paths: Sequence[Path]) -> tuple[list[Result], float]:
    """The runs kept in ``paths``; their settings must agree."""
    records = [json.loads(line) for p in paths for line in p.read_text().splitlines() if line.strip()]
    if not records:
        raise SystemExit("error: --report found no runs in " + " ".join(map(str, paths)))
    keys = ("preset", "target", "every", "episodes", "max_frames", "sb3_schedule")
    settings = {tuple(r.get(k, "interleaved" if k == "sb3_schedule" else None) for k in keys) for r in records}
    if len(settings) > 1:
        raise SystemExit(f"error: --report files mix settings {sorted(settings)} of {keys}")
    fields = set(Result.__dataclass_fields__)
    return [Result(**{k: v for k, v in r.items() if k in fields}) for r in records], float(records[0]["target"])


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


def run_sb3(plain: dict, target: float, max_frames: int, every: int, episodes: int,
            schedule: str = "interleaved") -> Result:
    """SB3's SAC on the preset; ``schedule="batched"`` collects ``train.frames_per_batch`` frames and then makes
    their updates, as ours does, instead of SB3's usual one frame then ``utd`` updates."""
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
    frames_per_update = int(plain["train"]["frames_per_batch"]) if schedule == "batched" else 1
    model = sb3.SAC("MlpPolicy", venv, learning_rate=float(algo["actor_lr"]), buffer_size=int(algo["buffer_size"]),
                    learning_starts=int(plain["train"]["init_random_frames"]), batch_size=int(algo["batch_size"]),
                    tau=float(algo["tau"]), gamma=float(algo["gamma"]), train_freq=(frames_per_update, "step"),
                    gradient_steps=int(utd * frames_per_update),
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
    print(f"\nTraining seconds (evaluation excluded) to a fresh evaluation with SR >= {target}\n")
    seeds = sorted({r.seed for r in results})
    names = [c for c in ("ours", "sb3") if any(r.contestant == c for r in results)]
    pair = len(names) == 2
    runs = {(r.contestant, r.seed): r for r in results}
    print("| seed | " + " | ".join(names) + (" | ours / SB3 |" if pair else " |"))
    print("|---|" + "---|" * (len(names) + pair))
    for s in seeds:
        cells = [runs[c, s].cell() if (c, s) in runs else "–" for c in names]
        if pair:
            both = ("ours", s) in runs and ("sb3", s) in runs
            cells.append(f"{runs['ours', s].seconds / runs['sb3', s].seconds:.2f}" if both else "–")
        print(f"| {s} | " + " | ".join(cells) + " |")
    medians = {c: statistics.median(r.seconds for r in results if r.contestant == c) for c in names}
    frames = {c: statistics.median(r.frames for r in results if r.contestant == c) for c in names}
    print("| median | " + " | ".join(f"{medians[c]:.0f} s ({frames[c]:.0f} frames)" for c in names)
          + (f" | {medians['ours'] / medians['sb3']:.2f} |" if pair else " |"))
    if pair:
        censored = any(not r.reached for r in results)
        print(f"\nours / SB3, median seconds: {medians['ours'] / medians['sb3']:.2f}; median frames: "
              f"{frames['ours'] / frames['sb3']:.2f}"
              + (" (a run marked > did not reach the target: its time is a lower bound)" if censored else ""))
    curves(results, names, seeds)


def curves(results: Sequence[Result], names: Sequence[str], seeds: Sequence[int]) -> None:
    """Each run's evaluations: success rate and training seconds at every evaluated frame count."""
    runs = {(r.contestant, r.seed): r for r in results}
    columns = [(c, s) for c in names for s in seeds if (c, s) in runs]
    marks = {key: {m[0]: m for m in runs[key].marks} for key in columns}
    frames = sorted({f for key in columns for f in marks[key]})
    print("\nEvaluations (SR, training seconds at the evaluation)\n")
    print("| frames | " + " | ".join(f"{c} seed {s}" for c, s in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for f in frames:
        cells = [f"{marks[k][f][2]:.2f} ({marks[k][f][1]:.0f} s)" if f in marks[k] else "" for k in columns]
        print(f"| {f} | " + " | ".join(cells) + " |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="stage1_best", help="an experiment preset training SAC")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--target", type=float, default=0.9)
    ap.add_argument("--every", type=int, default=12500, help="frames between evaluations")
    ap.add_argument("--episodes", type=int, default=50, help="episodes per evaluation")
    ap.add_argument("--max-frames", type=int, default=150000)
    ap.add_argument("--only", choices=("ours", "sb3"), default=None)
    ap.add_argument("--sb3-schedule", choices=("interleaved", "batched"), default="interleaved",
                    help="SB3 updates after every frame (its default) or after each batch of frames, as ours does")
    ap.add_argument("--out", type=Path, default=None, help="append each finished run to this JSON-lines file")
    ap.add_argument("--report", type=Path, nargs="+", default=None, help="print the table of runs kept by --out")
    args = ap.parse_args()
    if args.report:
        missing = [str(p) for p in args.report if not p.is_file()]
        if missing:
            ap.error(f"--report {' '.join(missing)}: no such file")
        report(*load(args.report))
        return
    for name, value, low in (("--every", args.every, 1), ("--episodes", args.episodes, 1),
                             ("--max-frames", args.max_frames, args.every)):
        if value < low:
            ap.error(f"{name}={value} is below {low}")
    if not 0.0 < args.target <= 1.0:
        ap.error(f"--target={args.target} is outside (0, 1]")
    settings = {"preset": args.preset, "target": args.target, "every": args.every, "episodes": args.episodes,
                "max_frames": args.max_frames, "sb3_schedule": args.sb3_schedule}
    results = []
    for seed in args.seeds:
        plain = preset_config(args.preset, seed, args.max_frames, args.every, args.episodes)
        for name in ("ours", "sb3"):
            if args.only not in (None, name):
                continue
            if name == "ours":
                results.append(run_ours(plain, args.target))
            else:
                results.append(run_sb3(plain, args.target, args.max_frames, args.every, args.episodes,
                                       args.sb3_schedule))
            print(f"{name} seed {seed}: {results[-1].cell()}", flush=True)
            if args.out is not None:
                save(results[-1], args.out, settings)
    report(results, args.target)


if __name__ == "__main__":
    main()
