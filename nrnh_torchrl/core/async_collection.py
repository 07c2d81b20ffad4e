"""Collection in its own process, so env stepping and gradient updates use both cores (opt-in).

``train.async_collection: true`` makes :class:`nrnh_torchrl.core.offpolicy.OffPolicyPhase` take its batches from
:func:`async_batches`: a spawned worker builds its own training env from a picklable factory, runs a torchrl
``Collector`` on a copy of the exploration policy, and sends each batch (with the env's observation
statistics, which the main process's training env adopts for evaluation and checkpoints) through a queue of
one. The first batch travels pickled; the main process then allocates a shared-memory batch of its structure
(:data:`SLOTS`) and hands it to the worker, which from then on writes each batch into it and sends only its
index: pickling a batch costs the main process many times more than a copy out of shared memory. After
the loop has finished with a batch, the main process copies the current policy weights and buffers into
shared memory. The worker waits until the main process has copied the previous batch out of the slot, picks
up the newest weights, and only then collects the next batch, so the policy that collects is at most one
batch behind the learner, the least lag that still overlaps collection with updates. The lag slows learning
while the policy still changes fast (``benchmarks/policy_lag.py``; README "Both cores in training"). Runs are
not bit-reproducible in this mode (the worker's env RNG is not checkpointed). Sync mode (the default) collects
in the main process.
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

from nrnh_torchrl.core.envs import obs_normalizer

POLL_S = 2.0  # how often the main process checks that a silent worker is still alive
JOIN_S = 20.0
SLOTS = 1  # shared batch: the worker fills it again once the main process has copied it out


def _put(q: mp.Queue, item: tuple, stop: object) -> bool:
    """Put ``item`` unless ``stop`` is set first; True when it was put."""
    while not stop.is_set():
        try:
            q.put(item, timeout=POLL_S)
            return True
        except queue.Full:
            continue
    return False


def _get(q: mp.Queue, stop: object) -> object | None:
    """The next item of ``q``, or None once ``stop`` is set."""
    while not stop.is_set():
        try:
            return q.get(timeout=POLL_S)
        except queue.Empty:
            continue
    return None


def _layout(td: TensorDictBase) -> tuple:
    """What a shared slot must match to take ``td``: batch size and every leaf's key, shape and dtype."""
    return tuple(td.batch_size), sorted((str(k), tuple(v.shape), v.dtype) for k, v in td.items(True, True))


def _worker(
    env_factory: Callable[[], EnvBase],
    shared_policy: TensorDictModuleBase,
    lock: object,
    version: object,
    settings: Mapping,
    norm_state: dict | None,
    batches: mp.Queue,
    slot_handover: mp.Queue,
    free: mp.Queue,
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
        slots: list[TensorDictBase] | None = None
        slot_layout = None
        batch_iter = iter(collector)
        while True:
            # wait for the main process to take the previous batch, then refresh the weights and collect: the
            # batch the learner takes next is collected with weights at most one batch old
            index = None
            if slots is not None:
                index = _get(free, stop)
                if index is None:  # stopped
                    break
            if version.value != seen:
                with lock, torch.no_grad():
                    seen = version.value
                    local.update_(shared)
            batch = next(batch_iter, None)
            if batch is None:
                break
            stats = pickle.dumps(norm.state_dict()) if norm is not None else None
            if slots is None or _layout(batch) != slot_layout:
                if index is not None:
                    free.put(index)  # not used: this batch travels pickled
                # plain pickle bytes: torch's queue pickler would pass shared-memory handles that die with
                # this process, and the last batches can outlive it
                sent = _put(batches, ("batch", pickle.dumps(batch.clone()), stats), stop)
                if sent and slots is None:
                    slots = _get(slot_handover, stop)
                    slot_layout = _layout(slots[0]) if slots is not None else None
            else:
                slots[index].update_(batch)
                sent = _put(batches, ("slot", index, stats), stop)
            if not sent:
                break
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
    batches, slot_handover, free = ctx.Queue(maxsize=1), ctx.Queue(), ctx.Queue()
    slots: list[TensorDictBase] | None = None
    norm = obs_normalizer(train_env)
    settings = {"frames_per_batch": frames_per_batch, "init_random_frames": init_random_frames,
                "total_frames": int(math.ceil(remaining / frames_per_batch) * frames_per_batch)}
    proc = ctx.Process(target=_worker, args=(env_factory, shared_policy, lock, version, settings,
                                             norm.state_dict() if norm is not None else None, batches, slot_handover,
                                             free, stop),
                       daemon=True)
    proc.start()
    try:
        while True:
            try:
                kind, payload, stats = batches.get(timeout=POLL_S)
            except queue.Empty:
                if not proc.is_alive():
                    raise RuntimeError(f"the collection worker exited (code {proc.exitcode}), no result") from None
                continue
            if kind == "done":
                return
            if kind == "error":
                raise RuntimeError(f"the collection worker failed:\n{payload}")
            if kind == "slot":
                batch = slots[payload].clone()
                free.put(payload)
            else:
                batch = pickle.loads(payload)
                if slots is None:  # the worker's shared batches, owned here so they outlive the worker
                    slots = [batch.clone().share_memory_() for _ in range(SLOTS)]
                    slot_handover.put(slots)
                    for index in range(SLOTS):
                        free.put(index)
            if norm is not None and stats is not None:
                norm.load_state_dict(pickle.loads(stats))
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
