"""Which TorchRL collector feeds the off-policy loop: ``train.collector`` picks one.

- ``sync`` (default): ``torchrl.collectors.Collector`` in the training process, on the training env itself. The
  only mode whose runs are bit-reproducible (with ``train.exact_resume``).
- ``async``: ``torchrl.collectors.AsyncCollector``, one worker process collecting while the learner updates, so
  env stepping and gradient steps use two cores.
- ``multi_sync``: ``MultiSyncCollector`` with ``train.collector_workers`` workers; each batch holds
  ``frames_per_batch / workers`` steps of every worker, collected in parallel.
- ``multi_async``: ``MultiAsyncCollector``; each batch is one worker's ``frames_per_batch`` steps, whichever
  finishes first.

In the process modes the workers build their envs from the run's env factory wrapped in ``torchrl.envs.EnvCreator``,
which puts the transforms' state in shared memory. The running observation statistics (``VecNormV2``) therefore
live in one place that every worker updates and the training env reads: evaluation, checkpoints and the replay's
sample-time normalisation see the statistics of every frame collected so far. Each worker keeps its own copy of
the policy weights (torchrl's ``SharedMemWeightSyncScheme(atomic=True)``) and takes the learner's after each
batch through the collector's ``update_policy_weights_``, so the collecting policy lags the learner by about one
batch per worker and never acts with weights half-way through an optimiser step. Each worker's env is seeded by
the collector's ``set_seed`` from the run's seed and the frames already collected, so a resumed run does not replay
the episodes it began with.

``train.async_collection=true`` is the older spelling of ``train.collector=async``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

from torchrl.collectors import AsyncCollector, BaseCollector, Collector, MultiAsyncCollector, MultiSyncCollector
from torchrl.envs import EnvBase, EnvCreator
from torchrl.envs.utils import ExplorationType
from torchrl.weight_update import SharedMemWeightSyncScheme

from nrnh_torchrl.core.envs import obs_normalizer
from nrnh_torchrl.core.errors import ConfigError

COLLECTORS = ("sync", "async", "multi_sync", "multi_async")
PROCESS_MODES = COLLECTORS[1:]
MULTI_MODES = ("multi_sync", "multi_async")


def collector_mode(train: Mapping) -> str:
    """``train.collector``, with ``train.async_collection=true`` read as ``async``; ConfigError on a bad value."""
    mode = train.get("collector", "sync")
    if mode not in COLLECTORS:
        raise ConfigError(f"train.collector={mode!r} is not known; allowed: {', '.join(COLLECTORS)}")
    legacy = train.get("async_collection", False)
    if not isinstance(legacy, bool):
        raise ConfigError(f"train.async_collection={legacy!r} is invalid; expected true or false")
    if legacy:
        if mode not in ("sync", "async"):
            raise ConfigError(f"train.async_collection=true (the older spelling of train.collector=async) "
                              f"contradicts train.collector={mode!r}; set only train.collector")
        return "async"
    return mode


def collector_workers(train: Mapping, mode: str) -> int:
    """Worker processes of ``mode``: ``train.collector_workers`` for the multi modes, else one."""
    if mode not in MULTI_MODES:
        return 1
    n = train.get("collector_workers", 2)
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"train.collector_workers={n!r} is invalid; expected an integer >= 1")
    if mode == "multi_sync" and int(train["frames_per_batch"]) % n:
        raise ConfigError(f"train.frames_per_batch={train['frames_per_batch']} is not a multiple of "
                          f"train.collector_workers={n}; expected a multiple (multi_sync takes as many steps "
                          f"from every worker)")
    return n


def shared_env_creator(env_factory: Callable[[], EnvBase], train_env: EnvBase) -> EnvCreator:
    """An ``EnvCreator`` of ``env_factory``'s envs whose transform state lives in shared memory, adopted by
    ``train_env``: from here on the workers' envs and ``train_env`` update and read one set of observation
    statistics, starting from ``train_env``'s current ones.

    ``EnvCreator`` steps a shadow env once to find that state; the shadow step's statistics are overwritten
    with ``train_env``'s before any worker starts.
    """
    norm = obs_normalizer(train_env)
    if norm is not None and getattr(norm, "_loc", None) is None and hasattr(norm, "_maybe_stateful_init"):
        norm._maybe_stateful_init(train_env.fake_tensordict()["next"])  # zero statistics, count 0
    creator = EnvCreator(env_factory)
    shared = creator.state_dict()
    _copy_into(shared, train_env.state_dict())
    train_env.load_state_dict(shared, strict=False)
    return creator


def _copy_into(shared: Mapping, source: Mapping) -> None:
    """Copy every tensor of ``source`` into the same-named shared tensor, in place (nested dicts included)."""
    for key, value in shared.items():
        if key not in source:
            continue
        if isinstance(value, Mapping):
            _copy_into(value, source[key])
        elif hasattr(value, "copy_"):
            value.copy_(source[key])


def make_collector(
    mode: str,
    *,
    train_env: EnvBase,
    env_factory: Callable[[], EnvBase] | None,
    policy: Any,
    frames_per_batch: int,
    total_frames: int,
    init_random_frames: int,
    workers: int = 1,
    seed: int = 0,
) -> BaseCollector:
    """The collector of ``mode`` for ``total_frames`` frames (rounded up to whole batches).

    ``init_random_frames`` counts frames of the whole run: the multi modes split it among their workers.
    """
    total = int(math.ceil(total_frames / frames_per_batch) * frames_per_batch)
    common = {"frames_per_batch": frames_per_batch, "total_frames": total,
              "exploration_type": ExplorationType.RANDOM}
    if mode == "sync":
        return Collector(train_env, policy, init_random_frames=init_random_frames, **common)
    if env_factory is None:
        raise ConfigError(f"train.collector={mode} needs a training env factory; this phase (curriculum stage or "
                          "warm-up) builds its env itself: set train.collector=sync")
    creator = shared_env_creator(env_factory, train_env)
    # atomic: each worker keeps its own copy of the weights and takes the learner's only at update_policy_weights_,
    # so a policy call never reads weights half-way through an optimiser step
    common["weight_sync_schemes"] = {"policy": SharedMemWeightSyncScheme(atomic=True)}
    if mode == "async":
        collector: BaseCollector = AsyncCollector(creator, policy, init_random_frames=init_random_frames, **common)
    else:
        cls = MultiSyncCollector if mode == "multi_sync" else MultiAsyncCollector
        collector = cls([creator] * workers, policy, init_random_frames=int(math.ceil(init_random_frames / workers)),
                        **common)
    collector.set_seed(seed)
    return collector
