"""Collection in its own process, so env stepping and gradient updates use both cores (issue 7, opt-in).

``train.async_collection: true`` makes :class:`nrnh_torchrl.offpolicy.OffPolicyPhase` take its batches from
:func:`async_batches`: a spawned worker builds its own training env from a picklable factory, runs a torchrl
``Collector`` on a copy of the exploration policy, and sends each batch (with the env's observation
statistics, which the main process's training env adopts for evaluation and checkpoints) through a queue of
one. After the loop has finished with a batch, the main process copies the current policy weights and
buffers into shared memory; the worker picks them up before its next batch. The policy is therefore up to two
batches stale, the price of overlapping collection with updates; runs are not bit-reproducible in this mode
(the worker's env RNG is not checkpointed). Sync mode (the default) is unchanged.
"""

from __future__ import annotations

import copy
import math
import pickle
import queue
import time
import traceback
from collections.abc import Callable, Iterator, Mapping

import torch
import torch.multiprocessing as mp
from tensordict import TensorDict, TensorDictBase
from tensordict.nn import TensorDictModuleBase
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType

from nrnh_torchrl.envs import obs_normalizer

POLL_S = 2.0  # how often the main process checks that a silent worker is still alive
JOIN_S = 20.0


def _worker(
    env_factory: Callable[[], EnvBase],
    shared_policy: TensorDictModuleBase,
    lock: object,
    version: object,
    settings: Mapping,
    norm_state: dict | None,
    batches: mp.Queue,
    stop: object,
) -> None:
    """Worker body: collect ``settings["total_frames"]`` frames, refreshing the policy from shared memory."""
    from torchrl.collectors import Collector

    torch.set_num_threads(1)
    env = collector = None
    try:
        env = env_factory()
        norm = obs_normalizer(env)
        if norm is not None and norm_state is not None:
            norm.load_state_dict(norm_state)
        policy = copy.deepcopy(shared_policy)
        local, shared = TensorDict.from_module(policy), TensorDict.from_module(shared_policy)
        seen = -1
        collector = Collector(env, policy, frames_per_batch=settings["frames_per_batch"],
                              total_frames=settings["total_frames"], init_random_frames=settings["init_random_frames"],
                              exploration_type=ExplorationType.RANDOM)
        for batch in collector:
            stats = norm.state_dict() if norm is not None else None
            while not stop.is_set():
                try:
                    # plain pickle bytes: torch's queue pickler would pass shared-memory handles that die with
                    # this process, and the last batches can outlive it
                    batches.put(("batch", pickle.dumps((batch.clone(), stats)), None), timeout=POLL_S)
                    break
                except queue.Full:
                    continue
            if stop.is_set():
                break
            if version.value != seen:
                with lock, torch.no_grad():
                    seen = version.value
                    local.update_(shared)
        batches.put(("done", None, None))
    except BaseException:  # report everything, the main process decides
        batches.put(("error", traceback.format_exc(), None))
    finally:
        if collector is not None:
            collector.shutdown()
        if env is not None and not env.is_closed:
            env.close()


def async_batches(
    env_factory: Callable[[], EnvBase],
    train_env: EnvBase,
    policy: TensorDictModuleBase,
    remaining: int,
    frames_per_batch: int,
    init_random_frames: int,
) -> Iterator[TensorDictBase]:
    """Yield collected batches from a worker process; between batches, publish ``policy``'s current weights.

    The generator's ``finally`` stops and joins the worker, so closing it (or an exception in the loop) never
    leaves a process behind.
    """
    ctx = mp.get_context("spawn")
    shared_policy = copy.deepcopy(policy).share_memory()
    source, shared = TensorDict.from_module(policy), TensorDict.from_module(shared_policy)
    lock, version, stop = ctx.Lock(), ctx.Value("l", 0), ctx.Event()
    batches = ctx.Queue(maxsize=1)
    norm = obs_normalizer(train_env)
    settings = {"frames_per_batch": frames_per_batch, "init_random_frames": init_random_frames,
                "total_frames": int(math.ceil(remaining / frames_per_batch) * frames_per_batch)}
    proc = ctx.Process(target=_worker, args=(env_factory, shared_policy, lock, version, settings,
                                             norm.state_dict() if norm is not None else None, batches, stop),
                       daemon=True)
    proc.start()
    try:
        while True:
            try:
                kind, payload, _ = batches.get(timeout=POLL_S)
            except queue.Empty:
                if not proc.is_alive():
                    raise RuntimeError(f"the collection worker exited (code {proc.exitcode}), no result") from None
                continue
            if kind == "done":
                return
            if kind == "error":
                raise RuntimeError(f"the collection worker failed:\n{payload}")
            batch, stats = pickle.loads(payload)
            if norm is not None and stats is not None:
                norm.load_state_dict(stats)
            yield batch
            with lock, torch.no_grad():
                shared.update_(source)
                version.value += 1
    finally:
        stop.set()
        deadline = time.monotonic() + JOIN_S
        while proc.is_alive() and time.monotonic() < deadline:  # drain, so a blocked worker sees the stop
            try:
                batches.get(timeout=0.2)
            except queue.Empty:
                pass
        if proc.is_alive():
            proc.terminate()
        proc.join()
