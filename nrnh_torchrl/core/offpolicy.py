"""The off-policy DRL phase: collect -> replay -> update -> evaluate -> checkpoint.

One loop serves every algorithm in the registry. Evaluation is deterministic on its own seeds; the
observation statistics used by the eval env are a frozen copy of the training env's at that moment.

Resume: a checkpoint holds the learner, the observation statistics, the counters, the global RNG streams
and the training env's own RNG. A PyBullet episode in progress cannot be saved, so a resumed run starts a
fresh episode where the killed run was mid-episode. With ``train.exact_resume=true`` (which needs
``train.save_replay_buffer=true``) every run also ends its current episode at each checkpoint and starts a
new collector, exactly as a resumed run does; an interrupted run then reproduces the uninterrupted one.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.data.replay_buffers import RandomSampler
from torchrl.envs import EnvBase
from tqdm import tqdm

from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.algorithms.registry import build_algorithm
from nrnh_torchrl.core.checkpoint import (
    CheckpointManager,
    check_disk_room,
    compact_replay_state,
    expand_replay_state,
)
from nrnh_torchrl.core.collectors import collector_mode, collector_workers, make_collector
from nrnh_torchrl.core.device import CPU, module_device
from nrnh_torchrl.core.envs import (
    OBS_KEY,
    RAW_OBS_KEY,
    UnbatchedView,
    copy_obs_stats,
    gym_envs,
    obs_normalizer,
    raw_replay,
)
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.learner import Learner
from nrnh_torchrl.core.lr_schedule import LRSchedule
from nrnh_torchrl.core.n_step import NStepReturns
from nrnh_torchrl.core.rng import rng_state, set_rng_state
from nrnh_torchrl.core.run_logger import MetricLogger
from nrnh_torchrl.core.running_norm import loc_scale
from nrnh_torchrl.core.scene_replay import enable_scene_replay, replaying_env, scene_replay_settings
from nrnh_torchrl.evaluation.direct import evaluate_direct
from nrnh_torchrl.evaluation.metrics import Episode, outcome_of, summarize

log = logging.getLogger(__name__)

REPLAY_KEYS = (
    "observation",
    "action",
    ("next", "observation"),
    ("next", "reward"),
    ("next", "done"),
    ("next", "terminated"),
)


@dataclass
class Progress:
    """Counters and histories that a checkpoint carries."""

    frames: int = 0
    episodes: int = 0
    eval_history: list[dict] = field(default_factory=list)
    recent_outcomes: list[str] = field(default_factory=list)
    # set when stop_fn ended training before the budget (so a resumed run does not train on)
    stopped_early: bool = False
    # the final evaluation, once done: a run killed after its last checkpoint but before summary.json
    # reuses it on resume instead of appending a second final entry to eval_history
    final_eval: dict | None = None


def finished_episodes(batch: TensorDictBase, term_names: list[str]) -> list[Episode]:
    """Episodes that ended inside a collected batch (shape [T], or [num_envs, T] from a batched env)."""
    nxt = batch.reshape(-1)["next"]
    done = nxt["done"].reshape(-1)
    out = []
    for i in torch.nonzero(done).reshape(-1).tolist():
        step = nxt[i]
        terms = None
        if term_names and "episode_reward_terms" in step.keys():
            terms = dict(zip(term_names, step["episode_reward_terms"].tolist(), strict=True))
        out.append(
            Episode(
                ret=float(step["episode_reward"]),
                length=int(step["step_count"]),
                outcome=outcome_of(bool(step.get("success", False)), bool(step.get("collision", False))),
                terms=terms,
            )
        )
    return out


def make_replay(algo: Mapping, device: torch.device = CPU) -> TensorDictReplayBuffer:
    """Uniform replay on the learner's ``device`` (the prioritized samplers need torchrl's C++ extension, which is
    not always available). Batches are drawn where they are stored, so a GPU learner samples on the GPU."""
    return TensorDictReplayBuffer(
        storage=LazyTensorStorage(int(algo["buffer_size"]), device=device),
        sampler=RandomSampler(),
        batch_size=int(algo["batch_size"]),
    )


def load_replay(replay: TensorDictReplayBuffer, compact: dict) -> None:
    """Load a checkpoint's replay state (:func:`compact_replay_state`) into ``replay``, on the buffer's device.

    torchrl assigns the loaded tensors to an empty storage as they are (on the CPU, where checkpoints load), so a
    buffer on another device gets them moved there.
    """
    storage = replay.storage
    device = getattr(storage, "device", None)
    device = None if device is None else torch.device(device)
    replay.load_state_dict(expand_replay_state(compact, storage.max_size, device))
    if storage._storage is not None and device is not None and device != storage._storage.device:
        storage._storage = storage._storage.to(device)  # a full (not compacted) state, as torchrl saved it


def uniform_sampler(replay: TensorDictReplayBuffer) -> Callable[[], TensorDictBase]:
    """``replay.sample`` for the plain uniform buffer of :func:`make_replay`, without its per-call bookkeeping.

    Draws the indices with the storage's own generator call (so the same seed gives the same batches as
    ``replay.sample()``) and indexes the stored leaves directly, several times faster than ``replay.sample()``.
    Any other buffer (another sampler, transforms, a non-tensor storage) gets ``replay.sample`` itself.
    """
    storage = replay._storage
    transform = replay._transform
    plain = (
        type(replay._sampler) is RandomSampler
        and type(storage) is LazyTensorStorage
        and replay._sample_unit is None
        and not getattr(replay._writer, "tracks_generations", False)
        and (transform is None or len(transform) == 0)
    )
    if not plain:
        return replay.sample
    batch_size = int(replay._batch_size)
    cache: list = [None, ()]  # the storage's TensorDict (replaced when a checkpoint is loaded) and its leaves

    def sample() -> TensorDictBase:
        data = storage._storage
        if data is None or len(storage) == 0:
            return replay.sample()  # lets torchrl raise its own error
        if cache[0] is not data:
            cache[0], cache[1] = data, tuple(data.items(True, True))
        index = storage._rand_given_ndim(batch_size)
        # index_select: the same rows as leaf[index] at lower cost
        return TensorDict({key: leaf.index_select(0, index) for key, leaf in cache[1]}, batch_size=[batch_size])

    return sample


def normalizing_sampler(sample: Callable[[], TensorDictBase], env: EnvBase) -> Callable[[], TensorDictBase]:
    """``sample`` with both observations of each batch normalised by ``env``'s current running statistics.

    The statistics are read from the normaliser's leaf tensors (:func:`loc_scale`, cheaper per batch than its
    ``loc`` / ``scale`` properties, the same values).
    """
    norm = obs_normalizer(env)

    def normalized() -> TensorDictBase:
        batch = sample()
        loc, scale = loc_scale(norm, OBS_KEY)
        device = batch[OBS_KEY].device
        if device != loc.device:  # a GPU learner's batch, the CPU env's statistics
            loc, scale = loc.to(device), scale.to(device)
        batch[OBS_KEY] = (batch[OBS_KEY] - loc) / scale
        batch["next", OBS_KEY] = (batch["next", OBS_KEY] - loc) / scale
        return batch

    return normalized


class OffPolicyPhase:
    """Trains one algorithm on one env to ``train.total_frames`` frames, resumable from a checkpoint."""

    def __init__(
        self,
        cfg: Mapping,
        run_dir: Path,
        train_env: EnvBase,
        eval_env: EnvBase,
        parts: AlgorithmParts,
        logger: MetricLogger,
        term_names: list[str],
        replay: TensorDictReplayBuffer | None = None,
        stop_fn: Callable[[list[dict], int], bool] | None = None,
        log_prefix: str = "",
        env_factory: Callable[[], EnvBase] | None = None,
    ) -> None:
        self.cfg = cfg
        self.run_dir = Path(run_dir)
        self.train_env = train_env
        self.eval_env = eval_env
        self.parts = parts
        self.learner = Learner(parts)
        self.logger = logger
        self.term_names = term_names
        self.ckpts = CheckpointManager(self.run_dir, keep=cfg["train"]["keep_checkpoints"])
        algo = cfg["algo"]
        # the learner's device: where the algorithm was built (nrnh_torchrl/core/device.py); the envs stay on the CPU
        self.device = module_device(parts.loss)
        # the policy the collector acts with: the learner's own on the CPU; for a GPU learner a twin built on the CPU
        # (specs, bounds and all), given the learner's weights after every batch
        self.acting_policy = parts.explore_policy
        self._learner_weights = None
        if self.device.type != "cpu":
            self.acting_policy = build_algorithm(algo, UnbatchedView(train_env)).explore_policy
            self._learner_weights = TensorDict.from_module(parts.explore_policy)
            TensorDict.from_module(self.acting_policy).data.update_(self._learner_weights.data)
        self.replay = replay if replay is not None else make_replay(algo, self.device)
        # called after each periodic evaluation with (eval history, frames); True ends training early
        self.stop_fn = stop_fn
        self.log_prefix = log_prefix
        # picklable builder of another training env like ``train_env``: the process collectors
        # (train.collector=async, multi_sync, multi_async; nrnh_torchrl/core/collectors.py) build their envs with it
        # train.failed_scene_replay: the training env (and the collection process's) replays failed scenes
        replay_settings = scene_replay_settings(cfg["train"])
        self.scene_replay = enable_scene_replay(train_env, replay_settings)
        self.env_factory = env_factory
        if env_factory is not None and replay_settings is not None:
            self.env_factory = partial(replaying_env, env_factory, replay_settings)
        self.progress = Progress()
        # obs_norm.replay=raw: the replay holds raw observations (see nrnh_torchrl.core.envs.raw_replay)
        self.raw_replay = raw_replay(cfg.get("obs_norm")) and RAW_OBS_KEY in train_env.observation_spec.keys()
        self._update_credit = 0.0
        self.checkpoints_written: list[str] = []
        self.n_step = self._n_step_returns(algo, parts)
        tr = cfg["train"]
        # built before any checkpoint is loaded: it reads the base rates off the fresh optimisers
        self.lr_schedule = LRSchedule(parts.groups, tr.get("lr_schedule", "constant"),
                                      tr.get("lr_final_fraction", 0.1), int(tr["init_random_frames"]),
                                      int(tr["total_frames"]))

    @staticmethod
    def _n_step_returns(algo: Mapping, parts: AlgorithmParts) -> NStepReturns | None:
        n = algo.get("n_step", 1)
        if not isinstance(n, int) or isinstance(n, bool) or n < 1:
            raise ConfigError(f"algo.n_step={n!r} is invalid; expected an integer >= 1")
        if n == 1:
            return None
        if not parts.n_step_targets:
            raise ConfigError(f"algo.n_step={n} needs a loss whose TD target reads steps_to_next_obs; "
                              f"algo={algo.get('name')!r} has none (allowed: sac, td3, ddpg; or algo.n_step=1)")
        return NStepReturns(n, float(algo["gamma"]))

    # ---------------------------------------------------------------- state
    def state_dict(self) -> dict:
        norm = obs_normalizer(self.train_env)
        state = {
            "learner": self.learner.state_dict(),
            "obs_norm": norm.state_dict() if norm is not None else None,
            "progress": vars(self.progress).copy(),
            "update_credit": self._update_credit,
            "rng": rng_state(),
            # the gymnasium env's own generator draws starts and layouts; without it a resumed run
            # would replay the episodes that followed the seed instead of continuing the stream
            # one state per training env copy (one dict for a single env, as older checkpoints hold)
            "env_rng": self._env_rng_state(),
            "scene_replay": None if self.scene_replay is None else self.scene_replay.state_dict(),
            "config": dict(self.cfg),
            "checkpoints_written": list(self.checkpoints_written),
            "extra_modules": {k: m.state_dict() for k, m in self.parts.extra_modules.items()},
        }
        if self.cfg["train"]["save_replay_buffer"]:
            state["replay"] = compact_replay_state(self.replay)
            # frames whose n-step window is still open: a resumed run starts a new episode, so it stores them cut
            state["n_step_pending"] = None if self.n_step is None else self.n_step.pending
        return state

    def load_state_dict(self, state: dict) -> None:
        self.learner.load_state_dict(state["learner"])
        norm = obs_normalizer(self.train_env)
        if norm is not None and state.get("obs_norm") is not None:
            norm.load_state_dict(state["obs_norm"])
        self.progress = Progress(**state["progress"])
        self._update_credit = float(state.get("update_credit", 0.0))
        self.checkpoints_written = list(state.get("checkpoints_written", []))
        for key, module in self.parts.extra_modules.items():
            module.load_state_dict(state["extra_modules"][key])
        if state.get("replay") is not None:
            load_replay(self.replay, state["replay"])
            if state.get("n_step_pending") is not None and self.n_step is not None:
                self.n_step.pending = state["n_step_pending"]
                self._flush_n_step()
        if state.get("env_rng") is not None:
            saved = state["env_rng"] if isinstance(state["env_rng"], list) else [state["env_rng"]]
            rngs = [env.np_random for env in gym_envs(self.train_env)]
            if len(saved) != len(rngs):
                raise CheckpointError(f"the checkpoint holds the random streams of {len(saved)} training envs; this "
                                      f"run steps {len(rngs)} (train.num_envs must stay as it was)")
            for rng, st in zip(rngs, saved, strict=True):
                rng.bit_generator.state = st
        if self.scene_replay is not None and state.get("scene_replay") is not None:
            self.scene_replay.load_state_dict(state["scene_replay"])
        set_rng_state(state["rng"])

    def _env_rng_state(self) -> dict | list[dict]:
        states = [env.np_random.bit_generator.state for env in gym_envs(self.train_env)]
        return states[0] if len(states) == 1 else states

    @property
    def exact_resume(self) -> bool:
        """Restart the collector at every checkpoint, so that runs resumed from one are bit-identical."""
        return bool(self.cfg["train"].get("exact_resume", False))

    def save_checkpoint(self) -> Path:
        name = self.ckpts.path_for(self.progress.frames).name
        if name not in self.checkpoints_written:
            self.checkpoints_written.append(name)
        path = self.ckpts.save(self.state_dict(), self.progress.frames)
        log.info("checkpoint %s", path)
        return path

    # ---------------------------------------------------------------- evaluation
    def evaluate(self, episodes: int) -> dict:
        """Deterministic evaluation with the training env's current observation statistics, frozen."""
        copy_obs_stats(self.train_env, self.eval_env)
        ev = self.cfg["eval"]
        eps = evaluate_direct(
            self.eval_env,
            self.parts.eval_policy,
            episodes,
            seed=int(self.cfg["seed"]) + int(ev["seed_offset"]),
            term_names=self.term_names,
        )
        return summarize(eps)

    def _log_eval(self, result: dict) -> None:
        self.progress.eval_history.append({"frames": self.progress.frames, **result})
        keys = ("success_rate", "collision_rate", "timeout_rate", "mean_return", "mean_length")
        self._log({f"eval/{k}": result[k] for k in keys})

    def _log(self, metrics: Mapping[str, object]) -> None:
        self.logger.log({self.log_prefix + k: v for k, v in metrics.items()}, step=self.progress.frames)

    def _replay_counts(self) -> dict[str, float]:
        """Scenes replayed so far and queued now (in-process collection only: with a process collector the
        workers' envs replay, and their queues are not seen here)."""
        if self.scene_replay is None or collector_mode(self.cfg["train"]) != "sync":
            return {}
        return {"train/replayed_scenes": float(self.scene_replay.replayed),
                "train/queued_scenes": float(len(self.scene_replay))}

    # ---------------------------------------------------------------- loop
    def _updates_for(self, frames: int) -> int:
        self._update_credit += float(self.cfg["train"]["utd_ratio"]) * frames
        n = int(math.floor(self._update_credit))
        self._update_credit -= n
        return n

    def _record_episodes(self, episodes: list[Episode]) -> None:
        for ep in episodes:
            self.progress.episodes += 1
            self.progress.recent_outcomes = (self.progress.recent_outcomes + [ep.outcome])[-100:]
            metrics = {"train/episode_return": ep.ret, "train/episode_length": ep.length,
                       "train/success": float(ep.outcome == "success"),
                       "train/collision": float(ep.outcome == "collision")}
            for name, value in (ep.terms or {}).items():
                metrics[f"train/reward_terms/{name}"] = value
            self._log(metrics)

    def _store(self, batch: TensorDictBase) -> None:
        flat = batch.reshape(-1)
        if self.parts.batch_postproc is not None:
            flat = self.parts.batch_postproc(flat)
        if not flat.numel():
            return
        if self.raw_replay:  # store the raw observations under the usual keys
            flat = flat.set(OBS_KEY, flat[RAW_OBS_KEY]).set(("next", OBS_KEY), flat["next", RAW_OBS_KEY])
        flat = flat.select(*REPLAY_KEYS, *self.parts.extra_replay_keys)
        if self.n_step is not None:
            flat = self.n_step(flat)
        if flat.numel():
            self.replay.extend(flat)

    def _flush_n_step(self) -> None:
        """Store the frames whose n-step window is open, cut where the stream stops (the env restarts)."""
        rows = None if self.n_step is None else self.n_step.flush()
        if rows is not None and rows.numel():
            self.replay.extend(rows)

    def checkpoint_bytes(self) -> int:
        """About how large one checkpoint is: the loss module's tensors, Adam's two moments per parameter, and the
        replay buffer's filled rows when ``train.save_replay_buffer`` keeps them (at most ``algo.buffer_size``)."""
        module = self.parts.loss
        params = sum(p.numel() * p.element_size() for p in module.parameters())
        buffers = sum(b.numel() * b.element_size() for b in module.buffers())
        size = 3 * params + buffers
        if self.cfg["train"]["save_replay_buffer"]:
            frame = self.train_env.fake_tensordict()
            per_row = sum(t.numel() * t.element_size() for t in frame.values(True, True))
            size += int(self.cfg["algo"]["buffer_size"]) * per_row
        return size

    def run(self, final_eval: bool = True) -> dict:
        """Train to ``train.total_frames`` (or until ``stop_fn``), then evaluate on ``eval.final_episodes``."""
        tr, ev = self.cfg["train"], self.cfg["eval"]
        total = int(tr["total_frames"])
        fpb = int(tr["frames_per_batch"])
        remaining = total - self.progress.frames
        check_disk_room(self.run_dir, self.checkpoint_bytes(), int(tr["keep_checkpoints"]))
        start = time.perf_counter()
        if remaining > 0 and not self.progress.stopped_early:
            self._collect(remaining, fpb, total, tr, ev)
        final = self.progress.final_eval
        if final_eval and final is None:
            log.info("final evaluation: %d episodes", int(ev["final_episodes"]))
            final = self.evaluate(int(ev["final_episodes"]))
            self._log_eval(final)
            self.progress.final_eval = final
        self.save_checkpoint()
        return {"final_eval": final, "wall_time_s": time.perf_counter() - start}

    def _collect(self, remaining: int, fpb: int, total: int, tr: Mapping, ev: Mapping) -> None:
        # One collector segment per checkpoint in exact-resume mode (see the module docstring), else one in all.
        while self._collect_segment(total - self.progress.frames, fpb, total, tr, ev):
            pass

    def _collect_segment(self, remaining: int, fpb: int, total: int, tr: Mapping, ev: Mapping) -> bool:
        """Collect and train until the budget, an early stop or (exact resume) a checkpoint; True = go on."""
        p = self.progress
        if remaining <= 0 or p.stopped_early:
            return False
        init_random = max(0, int(tr["init_random_frames"]) - p.frames)
        mode = collector_mode(tr)
        collector = make_collector(
            mode,
            train_env=self.train_env,
            env_factory=self.env_factory,
            policy=self.acting_policy,
            frames_per_batch=fpb,
            total_frames=remaining,
            init_random_frames=init_random,
            workers=collector_workers(tr, mode),
            # a resumed run's workers draw fresh episodes, not those the run began with
            seed=int(self.cfg["seed"]) + p.frames,
        )
        batches = iter(collector)
        every_eval, every_ckpt = int(ev["every_frames"]), int(tr["checkpoint_every_frames"])
        every_log = int(self.cfg["logger"].get("log_every_frames", 1000))
        next_eval = (p.frames // every_eval + 1) * every_eval
        next_ckpt = (p.frames // every_ckpt + 1) * every_ckpt
        next_log = (p.frames // every_log + 1) * every_log
        bar = tqdm(total=total, initial=p.frames, unit="fr", disable=not tr["progress_bar"], dynamic_ncols=True)
        t0, f0, last_sr = time.perf_counter(), p.frames, float("nan")
        lr_factor = self.lr_schedule.factor(p.frames)
        restart = False
        last_losses: dict[str, float] = {}
        sample = uniform_sampler(self.replay)
        if self.raw_replay:
            sample = normalizing_sampler(sample, self.train_env)
        try:
            for batch in batches:
                n = batch.numel()
                p.frames += n
                self._record_episodes(finished_episodes(batch, self.term_names))
                self._store(batch)
                if p.frames >= int(tr["init_random_frames"]):
                    lr_factor = self.lr_schedule.apply(p.frames)
                    n_updates = self._updates_for(n)
                    for i in range(n_updates):  # only the last update's losses can be logged: convert only those
                        reported = self.learner.update(sample(), report=i == n_updates - 1)
                        last_losses = reported or last_losses
                if self.parts.on_batch is not None:
                    self.parts.on_batch(p.frames)
                if self._learner_weights is not None:  # the CPU twin takes the GPU learner's weights
                    collector.update_policy_weights_(self._learner_weights)
                elif mode != "sync":  # the workers collect the next batches with the weights just learnt
                    collector.update_policy_weights_()
                if p.frames >= next_log:
                    next_log += every_log
                    fps = (p.frames - f0) / max(1e-9, time.perf_counter() - t0)
                    self._log({f"train/{k}": v for k, v in last_losses.items()}
                              | {"train/fps": fps, "train/lr_factor": lr_factor} | self._replay_counts())
                if p.frames >= next_eval and p.frames < total:
                    next_eval += every_eval
                    result = self.evaluate(int(ev["episodes"]))
                    self._log_eval(result)
                    last_sr = result["success_rate"]
                    if self.stop_fn is not None and self.stop_fn(p.eval_history, p.frames):
                        p.stopped_early = True
                        self.save_checkpoint()
                        break
                if p.frames >= next_ckpt and p.frames < total:
                    next_ckpt += every_ckpt
                    self.save_checkpoint()
                    if self.exact_resume:
                        # end the episode here, as a run resumed from this checkpoint will: fresh collector,
                        # env reset drawn from the RNG state just saved
                        restart = True
                        break
                bar.update(n)
                bar.set_postfix(fps=f"{(p.frames - f0) / max(1e-9, time.perf_counter() - t0):.0f}",
                                eval_sr=f"{last_sr:.2f}", episodes=p.episodes, refresh=False)
                if p.frames >= total:
                    break
        finally:
            bar.close()
            if mode == "sync":
                collector.shutdown(close_env=not restart)  # the next segment steps the same env
            else:
                collector.shutdown()  # stops and joins the worker processes and their envs
        self._flush_n_step()  # this stream of frames has ended
        return restart
