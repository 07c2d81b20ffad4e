"""CarSearch decisions per second with and without camera rendering, and CNN1 + CNN2 latency per decision.

A decision is one macro action (``env.step``). Trigger modes: ``never`` (no views), ``blocked`` (the paper: views
only when the front sensor fires), ``always`` (three views every step). The perception latency is what one blocked
decision costs on 1 torch thread: CNN1 on the three views (one batch of 3) and CNN2 on their O_co, measured with
freshly initialised networks (weights do not change the cost) or with ``--cnn1/--cnn2`` weights files. The paper's
reaction delay (three images → action, Jetson Nano) is 0.1 s (Table 4).

Run: ``python benchmarks/car_decisions.py [--steps N] [--repeats R] [--layout car_static_a]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from envs.car.search import CarSearchEnv
from nrnh_torchrl.models.cnn import CNN1, CNN2, load_model
from nrnh_torchrl.nrnh.vision import concat_views, single_views

PAPER_REACTION_S = 0.1
TRIGGERS = ("never", "blocked", "always")


def decision_rate(layout: str, trigger: str, steps: int, seed: int) -> tuple[float, float]:
    """Decisions per second of ``env.step`` (resets not timed) and the fraction of steps that rendered views."""
    env = CarSearchEnv(layout=layout, camera_trigger=trigger, success_source="external")
    actions = np.random.default_rng(seed).integers(len(env.config.actions), size=steps)
    env.reset(seed=seed)
    spent, rendered = 0.0, 0
    try:
        for action in actions:
            t0 = time.perf_counter()
            _, _, terminated, truncated, info = env.step(int(action))
            spent += time.perf_counter() - t0
            rendered += bool(info["views_taken"])
            if terminated or truncated:
                env.reset()
    finally:
        env.close()
    return steps / spent, rendered / steps


@torch.no_grad()
def perception_latency(cnn1: torch.nn.Module, cnn2: torch.nn.Module, views: torch.Tensor, repeats: int) -> dict:
    """Median seconds of CNN1 (3 views), CNN2 (O_co) and both, preprocessing included."""
    cnn1.eval()
    cnn2.eval()

    def run_cnn1() -> None:
        cnn1(single_views(views))

    def run_cnn2() -> None:
        cnn2(concat_views(views).unsqueeze(0))

    out = {}
    for name, fn in (("cnn1", run_cnn1), ("cnn2", run_cnn2)):
        fn()  # warm-up
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
        out[name] = statistics.median(times)
    out["both"] = out["cnn1"] + out["cnn2"]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per trigger (median reported)")
    parser.add_argument("--layout", default="car_static_a")
    parser.add_argument("--cnn1", default=None, help="CNN1 weights file (default: fresh network)")
    parser.add_argument("--cnn2", default=None, help="CNN2 weights file (default: fresh network)")
    args = parser.parse_args()
    torch.set_num_threads(1)

    print(f"CarSearch decisions/s ({args.layout}, {args.steps} random macro actions, median of {args.repeats})")
    for trigger in TRIGGERS:
        runs = [decision_rate(args.layout, trigger, args.steps, seed) for seed in range(args.repeats)]
        rate = statistics.median(r for r, _ in runs)
        frac = statistics.mean(f for _, f in runs)
        print(f"  camera_trigger={trigger:<8} {rate:8.1f} decisions/s  (views on {100 * frac:5.1f} % of steps)")

    env = CarSearchEnv(layout=args.layout, camera_trigger="never")
    env.reset(seed=0)
    views = torch.from_numpy(env.capture_views()[0])
    env.close()
    cnn1 = load_model(args.cnn1)[0] if args.cnn1 else CNN1()
    cnn2 = load_model(args.cnn2)[0] if args.cnn2 else CNN2()
    lat = perception_latency(cnn1, cnn2, views, repeats=50)
    print("Perception per blocked decision (1 torch thread, median of 50):")
    print(f"  CNN1 x 3 views {1e3 * lat['cnn1']:7.1f} ms   CNN2 on O_co {1e3 * lat['cnn2']:7.1f} ms   "
          f"both {1e3 * lat['both']:7.1f} ms   (paper: {1e3 * PAPER_REACTION_S:.0f} ms reaction delay, Jetson Nano)")


if __name__ == "__main__":
    main()
