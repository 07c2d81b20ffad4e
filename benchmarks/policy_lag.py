"""What async collection's policy lag costs in learning, on a toy task that SAC learns in about 2 500 frames.

``train.collector=async`` collects with weights about one batch behind the learner. To tell the lag from anything
else async mode changes, this runs the same config in the one-process loop with the collector's weights held ``k``
batches behind on purpose (``--lags``), and with ``train.collector=async`` (``--async``), over seeds, and prints
each run's final evaluation success (20 episodes). The one-process runs are deterministic.

    python benchmarks/policy_lag.py [--seeds 1 2 3 4 5] [--lags 0 1] [--async] [--frames 3000]

The toy: the obstacle-free arena shrunk to 4 m, goal (2.6, 2.6), starts in [0.8, 1.4]², success radius 0.7 m,
100-step episodes, goal-frame observations; SAC 64 x 64, batch 64.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import copy
import io
import statistics
import tempfile
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir
from tensordict import TensorDict

import nrnh_torchrl.core.collectors as collectors
from nrnh_torchrl.core.pipeline import run

CONF = Path(__file__).resolve().parents[1] / "conf"
TOY = ["env=spherenav_final", "logger=csv", "train.progress_bar=false", "env.params.arena_size=4.0",
       "env.params.goal=[2.6,2.6]", "env.params.start_low=0.8", "env.params.start_high=1.4",
       "env.params.success_radius=0.7", "+env.params.start_goal_min_dist=1.0", "env.params.max_steps=100",
       "env.params.frame=goal", "algo=sac", "algo.fast_losses=true", "algo.hidden_sizes=[64,64]",
       "algo.buffer_size=10000", "algo.batch_size=64", "train.frames_per_batch=50", "train.init_random_frames=200",
       "eval.episodes=20", "eval.every_frames=1000", "train.checkpoint_every_frames=100000"]
SyncCollector = collectors.Collector


def lagged_collector(lag: int) -> type:
    """A drop-in for the loop's Collector whose policy copy gets the learner's weights ``lag`` batches late."""

    class Lagged:
        def __init__(self, env: object, policy: torch.nn.Module, **kwargs: object) -> None:
            self.live = TensorDict.from_module(policy)
            behind = copy.deepcopy(policy)
            self.local = TensorDict.from_module(behind)
            self.history: collections.deque = collections.deque()
            self.inner = SyncCollector(env, behind, **kwargs)

        def __iter__(self):  # noqa: ANN204
            for batch in self.inner:
                yield batch  # the loop stores it and runs its updates before asking for the next
                self.history.append(self.live.detach().clone())
                if len(self.history) > lag:
                    with torch.no_grad():
                        self.local.update_(self.history.popleft())

        def shutdown(self, **kwargs: object) -> None:
            self.inner.shutdown(**kwargs)

    return Lagged


def train(overrides: list[str]) -> dict:
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        cfg = compose(config_name="train", overrides=TOY + overrides)
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):  # each run's report
        return run(cfg, run_dir=Path(tmp))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4, 5])
    ap.add_argument("--lags", type=int, nargs="*", default=[0, 1], help="one-process runs, collector k batches behind")
    ap.add_argument("--async", dest="async_mode", action="store_true", help="also train.collector=async")
    ap.add_argument("--frames", type=int, default=3000)
    args = ap.parse_args()
    modes = [(f"one process, lag {k}", k) for k in args.lags] + ([("async", None)] if args.async_mode else [])
    print(f"| mode | {' | '.join(f'seed {s}' for s in args.seeds)} | mean |")
    print("|---|" + "---|" * (len(args.seeds) + 1))
    for name, lag in modes:
        finals = []
        for seed in args.seeds:
            collectors.Collector = SyncCollector if lag in (None, 0) else lagged_collector(lag)
            summary = train([f"train.total_frames={args.frames}", f"seed={seed}",
                             f"train.collector={'async' if lag is None else 'sync'}"])
            finals.append(summary["eval"]["success_rate"])
        collectors.Collector = SyncCollector
        print(f"| {name} | {' | '.join(f'{v:.2f}' for v in finals)} | {statistics.mean(finals):.2f} |", flush=True)


if __name__ == "__main__":
    main()
