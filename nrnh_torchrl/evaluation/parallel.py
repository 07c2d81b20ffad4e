"""Run evaluation tasks across worker processes, one configuration per task, results in task order.

``import torchrl`` sets the start method to spawn, so tasks are top-level functions with picklable
arguments and every worker builds its own env and agent (PyBullet clients are per process). Each worker
uses one torch thread: the cores are shared by the workers, and extra intra-op threads only spin. The
pool is shut down in ``finally`` so a failing task never leaves workers behind. Results do not depend on
the number of workers: seeds belong to configurations, not to workers.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

import torch

from nrnh_torchrl.core.errors import ConfigError

T = TypeVar("T")
R = TypeVar("R")


def resolve_workers(workers: int | str, tasks: int) -> int:
    """``workers`` (an int >= 1 or "auto" = os.cpu_count()), capped at the number of tasks."""
    if workers == "auto":
        n = os.cpu_count() or 1
    elif isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1:
        n = workers
    else:
        raise ConfigError(f"workers={workers!r} is invalid; allowed: 'auto' or an integer >= 1")
    return max(1, min(n, tasks))


def _init_worker() -> None:
    torch.set_num_threads(1)


def map_tasks(fn: Callable[[T], R], tasks: Sequence[T], workers: int) -> list[R]:
    """``[fn(t) for t in tasks]`` over ``workers`` processes (in this process when workers == 1)."""
    if workers <= 1 or len(tasks) <= 1:
        return [fn(t) for t in tasks]
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"), initializer=_init_worker)
    try:
        futures = [pool.submit(fn, t) for t in tasks]
        return [f.result() for f in futures]
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
