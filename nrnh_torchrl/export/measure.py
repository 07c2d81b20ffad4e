"""What a deployed decision costs: parameters, weight bytes, peak memory and single-thread latency.

Latency is timed per call with ``time.perf_counter_ns`` after a warm-up, one decision (batch 1) per call, so
the median and p99 are what a robot loop sees. Memory comes from torch's profiler memory timeline: the tensors
that exist before the call (weights, input) and the peak of tensors created during it.
"""

from __future__ import annotations

import contextlib
import statistics
import time
import warnings
from collections.abc import Callable, Iterator, Sequence

import numpy as np
import torch
from torch import nn

MEMORY_METHOD = ("torch.profiler memory timeline (profile_memory=True) of one batch-1 decision: bytes held by "
                 "torch's CPU allocator; activations = peak of tensors created during the call, total = that plus "
                 "the tensors that existed before it (weights, input); onnxruntime: null, its own arena allocator is "
                 "invisible to torch's profiler")


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """torch on one intra-op thread for the block (the robot's single core); restores the previous setting."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def parameter_count(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


def weight_bytes(module: nn.Module) -> int:
    """Bytes of the module's parameters and buffers (shared storages counted once)."""
    seen: set[int] = set()
    total = 0
    for tensor in (*module.parameters(), *module.buffers()):
        key = tensor.untyped_storage().data_ptr()
        if key not in seen:
            seen.add(key)
            total += tensor.untyped_storage().nbytes()
    return total


def latency_ms(fn: Callable[[], object], decisions: int, warmup: int = 20) -> dict[str, float]:
    """Median and p99 wall time of ``fn()`` in milliseconds over ``decisions`` calls."""
    for _ in range(warmup):
        fn()
    times = np.empty(decisions, dtype=np.float64)
    for i in range(decisions):
        t0 = time.perf_counter_ns()
        fn()
        times[i] = time.perf_counter_ns() - t0
    times /= 1e6
    return {"median_ms": float(statistics.median(times)), "p99_ms": float(np.percentile(times, 99)),
            "n": int(decisions)}


def peak_memory(module: nn.Module | torch.jit.ScriptModule, inputs: Sequence[torch.Tensor]) -> dict[str, int] | None:
    """Peak bytes of one decision from the profiler memory timeline; None where the profiler cannot tell."""
    from torch.profiler import ProfilerActivity, profile

    try:
        with torch.inference_mode(), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            with profile(activities=[ProfilerActivity.CPU], profile_memory=True, record_shapes=True,
                         with_stack=True) as prof:
                module(*inputs)
            timeline = prof._memory_profile().timeline  # private but the source of export_memory_timeline
    except Exception:  # noqa: BLE001  (a profiler that cannot build the timeline just leaves the field empty)
        return None
    before = live = peak = 0
    for _, action, _, size in timeline:
        name = getattr(action, "name", str(action))
        if name == "PREEXISTING":
            before += size
        elif name == "CREATE":
            live += size
            peak = max(peak, live)
        elif name == "DESTROY":
            live -= size
    return {"activation_peak_bytes": int(peak), "preexisting_bytes": int(before),
            "total_peak_bytes": int(before + peak)}


def max_abs_diff(a: Sequence[np.ndarray], b: Sequence[np.ndarray]) -> float:
    """Largest absolute difference over every output of two runs."""
    return float(max(np.max(np.abs(np.asarray(x, dtype=np.float64) - np.asarray(y, dtype=np.float64)))
                     for x, y in zip(a, b, strict=True)))
