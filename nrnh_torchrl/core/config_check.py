"""Start-up validation of the composed config: one clear line per mistake, before anything is built.

Hydra already rejects unknown group values and unknown keys (struct mode); this adds types and
ranges, so ``train.total_frames=abc`` or ``eval.episodes=0`` fail at once instead of deep in a run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import torch

from nrnh_torchrl.core.collectors import MULTI_MODES, collector_mode, collector_workers
from nrnh_torchrl.core.device import CPU, resolve_device
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.run_logger import BACKENDS
from nrnh_torchrl.core.scene_replay import scene_replay_settings


def _get(cfg: Mapping, dotted: str) -> Any:
    node: Any = cfg
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(f"missing config key {dotted!r}")
        node = node[part]
    return node


def _int(lo: int) -> tuple[Callable[[Any], bool], str]:
    return (lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= lo), f"an integer >= {lo}"


def _num(lo: float, strict: bool = False) -> tuple[Callable[[Any], bool], str]:
    def ok(v: Any) -> bool:
        return isinstance(v, int | float) and not isinstance(v, bool) and (v > lo if strict else v >= lo)

    return ok, f"a number {'>' if strict else '>='} {lo}"


_BOOL = ((lambda v: isinstance(v, bool)), "true or false")

RULES: dict[str, tuple[Callable[[Any], bool], str]] = {
    "seed": _int(0),
    "train.total_frames": _int(1),
    "train.frames_per_batch": _int(1),
    "train.init_random_frames": _int(0),
    "train.utd_ratio": _num(0.0, strict=True),
    "train.checkpoint_every_frames": _int(1),
    "train.keep_checkpoints": _int(1),
    "train.save_replay_buffer": _BOOL,
    "train.progress_bar": _BOOL,
    "obs_norm.enabled": _BOOL,
    "eval.episodes": _int(1),
    "eval.every_frames": _int(1),
    "eval.final_episodes": _int(1),
    "eval.seed_offset": _int(1),
    "algo.gamma": _num(0.0),
    "algo.tau": _num(0.0, strict=True),
    "algo.batch_size": _int(1),
    "algo.buffer_size": _int(1),
    # algorithm-specific keys: checked when the algorithm has them (torch would raise a bare ValueError later)
    "algo.lr": _num(0.0, strict=True),
    "algo.actor_lr": _num(0.0, strict=True),
    "algo.critic_lr": _num(0.0, strict=True),
    "algo.alpha_lr": _num(0.0, strict=True),
    "algo.alpha_init": _num(0.0, strict=True),
    "algo.num_qvalue_nets": _int(1),
    "algo.policy_delay": _int(1),
    "algo.policy_noise": _num(0.0),
    "algo.noise_clip": _num(0.0),
    "algo.exploration_sigma": _num(0.0),
    "algo.target_update_interval": _int(1),
    "logger.log_every_frames": _int(1),
}


def _check_num_envs(cfg: Mapping) -> None:
    """``train.num_envs``: an integer >= 1 dividing ``train.frames_per_batch``; with more than one env, the options
    that follow one env's stream of steps (n-step returns, Deep SARSA's next action, failed-scene replay, the
    collection process) are refused rather than mixing the copies' steps."""
    n = cfg["train"].get("num_envs", 1)
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"train.num_envs={n!r} is invalid; expected an integer >= 1")
    if n == 1:
        return
    fpb = cfg["train"]["frames_per_batch"]
    if fpb % n:
        raise ConfigError(f"train.frames_per_batch={fpb} is not a multiple of train.num_envs={n}; expected a "
                          f"multiple (each batch holds the same number of steps of every env)")
    clashes = {
        "algo.kind": cfg["algo"].get("kind", "offpolicy") != "offpolicy",
        "algo.n_step": cfg["algo"].get("n_step", 1) != 1,
        "algo.name": cfg["algo"].get("name") == "deep_sarsa",
        "train.collector": collector_mode(cfg["train"]) != "sync",
        "train.failed_scene_replay.prob": scene_replay_settings(cfg["train"]) is not None,
    }
    bad = [key for key, clash in clashes.items() if clash]
    if bad:
        key = bad[0]
        value = collector_mode(cfg["train"]) if key == "train.collector" else _get(cfg, key)
        raise ConfigError(f"train.num_envs={n} cannot be combined with {key}={value!r} (it follows one env's "
                          f"stream of steps); allowed with num_envs > 1: off-policy sac / td3 / ddpg / dqn with "
                          "algo.n_step=1, train.collector=sync and no failed-scene replay")


def _job(cfg: Mapping) -> str:
    """The job a config runs (``job=auto``: the tri-fold pipeline on the car envs, else a training run)."""
    job = cfg.get("job", "auto")
    if job == "auto":
        job = "trifold" if cfg["env"].get("family") == "car" else "train"
    return job


def _check_collector(cfg: Mapping) -> None:
    """``train.collector`` and ``train.collector_workers``; a process collector is refused with exact resume (its
    workers' timing decides which weights collect which frame), and the multi modes with the options that follow
    one env's stream of steps (their batches interleave several workers' streams)."""
    tr = cfg["train"]
    mode = collector_mode(tr)
    collector_workers(tr, mode)
    if mode == "sync":
        return
    job = _job(cfg)
    if job != "train" or cfg["algo"].get("kind", "offpolicy") != "offpolicy":
        # the curriculum and the warm-up build their stage envs themselves; the tri-fold pipeline and the tabular
        # learners have loops of their own
        raise ConfigError(f"train.collector={mode} applies to single off-policy training runs; this config runs "
                          f"job={job!r} with algo.kind={cfg['algo'].get('kind', 'offpolicy')!r}, which collects in "
                          "its own loop: allowed here: train.collector=sync")
    if tr.get("exact_resume", False):
        raise ConfigError(f"train.collector={mode} cannot be combined with train.exact_resume=true (the worker "
                          "processes' timing makes a run non-reproducible); allowed with exact_resume: "
                          "train.collector=sync")
    if mode not in MULTI_MODES:
        return
    clashes = {
        "algo.n_step": cfg["algo"].get("n_step", 1) != 1,
        "algo.name": cfg["algo"].get("name") == "deep_sarsa",
    }
    bad = [key for key, clash in clashes.items() if clash]
    if bad:
        raise ConfigError(f"train.collector={mode} cannot be combined with {bad[0]}={_get(cfg, bad[0])!r} (its "
                          "batches interleave several workers' steps); allowed: train.collector=sync or async")


def learner_device(cfg: Mapping) -> torch.device:
    """The device the config's learner runs on: ``device`` resolved (:func:`resolve_device`).

    Off the CPU it runs the off-policy learner of a training run or a curriculum with in-process collection. The
    tri-fold pipeline, the tabular learners and the process collectors train on the CPU: ``device=auto`` then
    means the CPU, and an explicit ``cuda`` is refused in one line rather than silently run there.
    """
    spec = cfg.get("device", "cpu")
    device = resolve_device(spec)
    if device.type == "cpu":
        return device
    job, kind, mode = _job(cfg), cfg["algo"].get("kind", "offpolicy"), collector_mode(cfg["train"])
    if job in ("train", "curriculum") and kind == "offpolicy" and mode == "sync":
        return device
    if spec == "auto":
        return CPU
    if mode != "sync":
        raise ConfigError(f"device={spec!r} cannot be combined with train.collector={mode} (its workers act with "
                          "the learner's weights in CPU shared memory); allowed with a GPU learner: "
                          "train.collector=sync")
    raise ConfigError(f"device={spec!r} runs the off-policy learner (job=train or curriculum); this config runs "
                      f"job={job!r} with algo.kind={kind!r}, which trains on the CPU: allowed here: device=cpu")


def check_config(cfg: Mapping) -> None:
    """Raise ConfigError on the first value of the wrong type or out of range."""
    for key, (ok, allowed) in RULES.items():
        if key.startswith("algo.") and key.split(".", 1)[1] not in cfg["algo"]:
            continue  # algorithm-specific (tabular methods have no replay buffer, for instance)
        value = _get(cfg, key)
        if not ok(value):
            raise ConfigError(f"{key}={value!r} is invalid; expected {allowed}")
    _check_collector(cfg)
    _check_num_envs(cfg)
    schedule = cfg["train"].get("lr_schedule", "constant")
    if schedule != "constant" and cfg["algo"].get("kind", "offpolicy") != "offpolicy":
        raise ConfigError(f"train.lr_schedule={schedule!r} applies to off-policy training (algo.kind=offpolicy); "
                          f"algo.kind={cfg['algo']['kind']!r} does not read it: allowed here: constant")
    replay = scene_replay_settings(cfg["train"])
    if replay is not None and (cfg["algo"].get("kind", "offpolicy") != "offpolicy"
                               or cfg["env"].get("family", "spherenav") != "spherenav"):
        raise ConfigError(f"train.failed_scene_replay.prob={replay['prob']} applies to off-policy training on "
                          f"SphereNav envs; algo.kind={cfg['algo'].get('kind', 'offpolicy')!r} on env family "
                          f"{cfg['env'].get('family')!r} does not read it: allowed here: prob=0")
    exact = cfg["train"].get("exact_resume", False)
    if not isinstance(exact, bool):
        raise ConfigError(f"train.exact_resume={exact!r} is invalid; expected true or false")
    if exact and not cfg["train"]["save_replay_buffer"]:
        raise ConfigError("train.exact_resume=true needs train.save_replay_buffer=true (a resumed run must get "
                          "the replay buffer back to reproduce the uninterrupted one)")
    if cfg["seed"] >= 2**63:
        # torch seeds take 64 bits, and evaluation and curriculum stages add offsets to the seed
        raise ConfigError(f"seed={cfg['seed']!r} is invalid; expected an integer in [0, 2**63)")
    decay = cfg["obs_norm"].get("decay", 0.9999)
    if isinstance(decay, bool) or not isinstance(decay, int | float) or not 0.0 < decay <= 1.0:
        raise ConfigError(f"obs_norm.decay={decay!r} is invalid; expected a number in (0, 1]")
    algo = cfg["algo"]
    if "buffer_size" in algo and "batch_size" in algo and algo["buffer_size"] < algo["batch_size"]:
        raise ConfigError(f"algo.buffer_size={cfg['algo']['buffer_size']} is below algo.batch_size="
                          f"{cfg['algo']['batch_size']}; expected buffer_size >= batch_size (a batch is drawn from it)")
    if not 0.0 <= cfg["algo"].get("gamma", 0.0) <= 1.0:
        raise ConfigError(f"algo.gamma={cfg['algo']['gamma']!r} is invalid; expected a number in [0, 1]")
    learner_device(cfg)
    if cfg["threads"] != "auto" and not (isinstance(cfg["threads"], int) and cfg["threads"] >= 1):
        raise ConfigError(f"threads={cfg['threads']!r} is invalid; expected 'auto' or an integer >= 1")
    if cfg["logger"]["backend"] not in BACKENDS:
        raise ConfigError(f"logger.backend={cfg['logger']['backend']!r} is not known; allowed: {', '.join(BACKENDS)}")
    hidden = cfg["algo"].get("hidden_sizes")
    if hidden is not None and (not hidden or not all(isinstance(h, int) and h >= 1 for h in hidden)):
        raise ConfigError(f"algo.hidden_sizes={list(hidden)!r} is invalid; expected a non-empty list of ints >= 1")
    layer_norm = cfg["algo"].get("critic_layer_norm", False)
    if not isinstance(layer_norm, bool):
        raise ConfigError(f"algo.critic_layer_norm={layer_norm!r} is invalid; allowed: true, false")
    if cfg.get("reward") is not None and cfg["reward"].get("terms") is not None:
        for name, term in cfg["reward"]["terms"].items():
            if not isinstance(term, Mapping) or not isinstance(term.get("weight"), int | float):
                raise ConfigError(f"reward.terms.{name}={term!r} is invalid; expected a mapping with a numeric weight")
