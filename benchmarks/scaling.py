"""How step, update and evaluation costs scale with the knobs that experiments turn (quick tables).

Four short markdown tables, each measured in this process with alternating repeats and medians:

1. SphereNav step time versus the number of obstacles (static only, dynamic only, both), 24 rays;
2. step time versus lidar rays (2 static + 1 dynamic, the stage-1 scene);
3. SAC update time versus batch size and hidden width (our learner, 31-dim observation, 2-dim action);
4. evaluation wall time versus worker processes (``nrnh_torchrl.evaluation.parallel.map_tasks``, the pool that
   ``evaluate.py`` uses; one task = a few episodes of a fixed random-weight policy on its own seed).

Obstacle rows use a 20 m arena with small clearances so that 16 + 16 obstacles fit; every row uses that scene.

    python benchmarks/scaling.py [--tables env rays update eval] [--steps 600] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable

import numpy as np
import torch
from omegaconf import OmegaConf

OBSTACLES = (1, 2, 4, 8, 16)
RAYS = (8, 24, 72, 180)
BATCHES = (64, 128, 256, 512)
WIDTHS = (64, 128, 256)
WORKERS = (1, 2)
CROWDED = dict(arena_size=20.0, static_clearance=0.8, dynamic_clearance=0.8, max_steps=400)


def step_us(env_kwargs: dict, steps: int) -> float:
    """Mean µs per ``SphereNavEnv.step`` on random actions (resets not timed)."""
    from envs import SphereNavEnv

    env = SphereNavEnv(**env_kwargs)
    actions = np.random.default_rng(0).uniform(-1, 1, size=(steps, 2)).astype(np.float32)
    env.reset(seed=0)
    spent = 0.0
    for a in actions:
        t0 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(a)
        spent += time.perf_counter() - t0
        if terminated or truncated:
            env.reset()
    env.close()
    return 1e6 * spent / steps


def interleaved(cases: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    """Median of each case over ``repeats`` rounds, every round running all cases (load hits all alike)."""
    runs: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for k, fn in cases.items():
            runs[k].append(fn())
    return {k: statistics.median(v) for k, v in runs.items()}


def table_obstacles(steps: int, repeats: int) -> None:
    kinds = {"static": (1, 0), "dynamic": (0, 1), "static + dynamic": (1, 1)}
    cases = {f"{kind}/{n}": (lambda s=n * a, d=n * b: step_us(dict(CROWDED, n_static=s, n_dynamic=d), steps))
             for n in OBSTACLES for kind, (a, b) in kinds.items()}
    cases["none"] = lambda: step_us(dict(CROWDED, n_static=0, n_dynamic=0), steps)
    med = interleaved(cases, repeats)
    print(f"\nSphereNav step µs vs obstacles (20 m arena, 24 rays; no obstacles: {med['none']:.0f} µs)\n")
    print("| n | " + " | ".join(f"{k} (n each)" if k == "static + dynamic" else k for k in kinds) + " |")
    print("|---|" + "---|" * len(kinds))
    for n in OBSTACLES:
        print(f"| {n} | " + " | ".join(f"{med[f'{k}/{n}']:.0f}" for k in kinds) + " |")


def table_rays(steps: int, repeats: int) -> None:
    cases = {r: (lambda r=r: step_us(dict(preset="stage1", lidar_rays=r), steps)) for r in RAYS}
    med = interleaved(cases, repeats)
    print("\nSphereNav step µs vs lidar rays (stage 1: 2 static + 1 dynamic)\n")
    print("| rays | µs/step | steps/s |")
    print("|---|---|---|")
    for r in RAYS:
        print(f"| {r} | {med[r]:.0f} | {1e6 / med[r]:.0f} |")


def update_ms(learner: object, rb: object, n: int) -> float:
    for _ in range(5):
        learner.update(rb.sample(), report=False)
    t0 = time.perf_counter()
    for _ in range(n):
        learner.update(rb.sample(), report=False)
    return 1e3 * (time.perf_counter() - t0) / n


def random_replay(env: object, size: int) -> object:
    """``size`` random transitions shaped like ``env``'s, in a torchrl replay buffer's storage layout."""
    td = env.fake_tensordict().expand(size).clone()
    obs = td["observation"].shape[-1]
    td["observation"], td["next", "observation"] = torch.randn(size, obs), torch.randn(size, obs)
    td["action"] = torch.rand(size, 2) * 2 - 1
    td["next", "reward"] = torch.randn(size, 1)
    td["next", "done"] = torch.rand(size, 1) < 0.01
    td["next", "terminated"] = td["next", "done"].clone()
    return td.select("observation", "action", ("next", "observation"), ("next", "reward"), ("next", "done"),
                     ("next", "terminated"))


def sac_update_case(env: object, data: object, width: int, batch: int, updates: int,
                    fast_losses: bool = False) -> Callable[[], float]:
    """A timing case: ms per update of our SAC learner (conf/algo/sac.yaml at ``width``/``batch``) on ``data``."""
    from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

    from nrnh_torchrl.algorithms import build_algorithm
    from nrnh_torchrl.core.learner import Learner

    cfg = OmegaConf.to_container(OmegaConf.load("conf/algo/sac.yaml"))
    cfg.update(batch_size=batch, hidden_sizes=[width, width], fast_losses=fast_losses)
    learner = Learner(build_algorithm(cfg, env))
    rb = TensorDictReplayBuffer(storage=LazyTensorStorage(len(data)), batch_size=batch)
    rb.extend(data)
    return lambda: update_ms(learner, rb, updates)


def stage1_env() -> object:
    from nrnh_torchrl.core.envs import make_env

    return make_env(OmegaConf.to_container(OmegaConf.load("conf/env/spherenav_stage1.yaml")), None, 0, None)


def table_update(updates: int, repeats: int) -> None:
    env = stage1_env()
    data = random_replay(env, 20_000)
    obs = data["observation"].shape[-1]
    cases = {(w, b): sac_update_case(env, data, w, b, updates) for w in WIDTHS for b in BATCHES}
    env.close()
    med = interleaved(cases, repeats)
    print(f"\nSAC update ms vs batch size and width ({torch.get_num_threads()} torch thread(s), twin Q, "
          f"{obs}-dim observation)\n")
    print("| width \\ batch | " + " | ".join(str(b) for b in BATCHES) + " |")
    print("|---|" + "---|" * len(BATCHES))
    for width in WIDTHS:
        print(f"| {width}x{width} | " + " | ".join(f"{med[(width, b)]:.2f}" for b in BATCHES) + " |")


EVAL_EPISODES, EVAL_MAX_STEPS = 40, 600


def noop_task(seed: int) -> int:
    return seed


def eval_task(seed: int) -> float:
    """A few episodes of a fixed random-weight MLP on SphereNav stage 1 (a stand-in for one suite entry)."""
    from envs import SphereNavEnv

    env = SphereNavEnv(preset="stage1", max_steps=EVAL_MAX_STEPS)
    torch.manual_seed(seed)
    net = torch.nn.Sequential(torch.nn.Linear(env.observation_space.shape[0], 64), torch.nn.ReLU(),
                              torch.nn.Linear(64, 2), torch.nn.Tanh())
    total = 0.0
    for episode in range(EVAL_EPISODES):
        obs, _ = env.reset(seed=seed * 100 + episode)
        done = False
        while not done:
            with torch.no_grad():
                action = net(torch.as_tensor(obs)).numpy()
            obs, reward, terminated, truncated, _ = env.step(action)
            total += reward
            done = terminated or truncated
    env.close()
    return total


def table_eval(repeats: int, tasks: int = 4) -> None:
    from nrnh_torchrl.evaluation.parallel import map_tasks

    def wall(fn: Callable[[int], object], workers: int) -> float:
        t0 = time.perf_counter()
        map_tasks(fn, list(range(tasks)), workers)
        return time.perf_counter() - t0

    cases = {w: (lambda w=w: wall(eval_task, w)) for w in WORKERS}
    cases["pool"] = lambda: wall(noop_task, max(WORKERS))
    med = interleaved(cases, repeats)
    print(f"\nEvaluation wall time vs worker processes ({tasks} tasks x {EVAL_EPISODES} episodes, "
          f"≤ {EVAL_MAX_STEPS} steps each; workers > 1 include starting the spawn pool, which alone took "
          f"{med['pool']:.2f} s for {max(WORKERS)} workers)\n")
    print("| workers | wall s | speed-up vs 1 |")
    print("|---|---|---|")
    for w in WORKERS:
        print(f"| {w} | {med[w]:.2f} | {med[WORKERS[0]] / med[w]:.2f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tables", nargs="+", default=["env", "rays", "update", "eval"],
                    choices=["env", "rays", "update", "eval"])
    ap.add_argument("--steps", type=int, default=600, help="env steps per measurement")
    ap.add_argument("--updates", type=int, default=30, help="updates per measurement")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1, help="torch threads for the update table")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    print(f"load average (1, 5, 15 min) at start: {os.getloadavg()}; {os.cpu_count()} CPUs")
    if "env" in args.tables:
        table_obstacles(args.steps, args.repeats)
    if "rays" in args.tables:
        table_rays(args.steps, args.repeats)
    if "update" in args.tables:
        table_update(args.updates, args.repeats)
    if "eval" in args.tables:
        table_eval(args.repeats)
    print(f"\nload average (1, 5, 15 min) at end: {os.getloadavg()}")


if __name__ == "__main__":
    main()
