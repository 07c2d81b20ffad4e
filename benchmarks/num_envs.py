"""Training frames/s against ``train.num_envs``: N SphereNav copies stepped in lockstep as one batched env.

Runs the whole training job (``nrnh_torchrl.core.pipeline.run``: collection, replay, updates at UTD 1) for
``--frames`` frames with each N in turn, alternating over ``--repeats`` rounds, and prints each N's median frames/s
and its ratio to N = 1 measured in the same run. Evaluation is pushed past the end of training and the final
evaluation is one short episode, so the numbers are collection and learning only.

    python benchmarks/num_envs.py [--frames 3000] [--repeats 2] [--num-envs 1 2 4] [--algo sac] [--width 256]

One process: the copies step one after another, so what batching buys is one policy call for N observations;
the simulator's own cost per frame does not shrink.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir

from nrnh_torchrl.core.pipeline import run

CONF = Path(__file__).resolve().parents[1] / "conf"


def one_run(n: int, frames: int, algo: str, width: int) -> float:
    overrides = [
        "env=spherenav_stage1", f"algo={algo}", "logger=none", "train.progress_bar=false",
        f"train.total_frames={frames}", f"train.num_envs={n}", f"train.frames_per_batch={50 * n}",
        "train.init_random_frames=500", f"train.checkpoint_every_frames={frames}", f"eval.every_frames={frames * 10}",
        "eval.final_episodes=1", "env.params.max_steps=300", f"algo.hidden_sizes=[{width},{width}]",
    ]
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose(config_name="train", overrides=overrides)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = run(cfg, run_dir=Path(tmp) / "run")
        wall = time.perf_counter() - t0
    assert summary["frames"] >= frames  # whole batches: a multiple of frames_per_batch
    return summary["frames"] / wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--num-envs", type=int, nargs="+", default=[1, 2, 4])
    ap.add_argument("--algo", default="sac")
    ap.add_argument("--width", type=int, default=256)
    ap.add_argument("--out", type=Path, default=None, help="also write the table (markdown) here")
    args = ap.parse_args()
    load = os.getloadavg()[0]
    got: dict[int, list[float]] = {n: [] for n in args.num_envs}
    for _ in range(args.repeats):
        for n in args.num_envs:
            got[n].append(one_run(n, args.frames, args.algo, args.width))
    base = statistics.median(got[args.num_envs[0]])
    lines = [f"{args.algo} {args.width} x {args.width}, {args.frames} frames, UTD 1, {args.repeats} rounds, "
             f"load average before {load:.1f}", "",
             f"| num_envs | frames/s (median) | runs | ratio to num_envs={args.num_envs[0]} |", "|---|---|---|---|"]
    for n, fps in got.items():
        runs = ", ".join(f"{f:.1f}" for f in fps)
        lines.append(f"| {n} | {statistics.median(fps):.1f} | {runs} | {statistics.median(fps) / base:.2f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out is not None:
        args.out.write_text(f"`python benchmarks/num_envs.py {' '.join(sys.argv[1:])}`\n\n" + text)


if __name__ == "__main__":
    main()
