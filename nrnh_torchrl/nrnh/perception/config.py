"""The ``perception:`` config section (conf/phase/perception.yaml), checked into typed settings.

Every mistake is a ConfigError naming the key (``perception.cnn2.epochs=-1 is invalid; expected ...``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.nrnh.perception.data import DriveConfig

_NET_KEYS = ("dataset_size", "test_size", "epochs", "lr", "batch_size", "balance", "augment", "init_weights")
_CNN2_KEYS = (*_NET_KEYS, "input_size", "size_sweep")
_CNN1_KEYS = (*_NET_KEYS, "width", "input_size")
_TOP_KEYS = ("seed", "test_seed_offset", "threads", "out_dir", "dataset_dir", "collect", "cnn1", "cnn2")


@dataclass(frozen=True)
class NetSettings:
    dataset_size: int
    test_size: int
    epochs: int
    lr: float
    batch_size: int
    balance: bool
    augment: bool
    init_weights: str | None
    input_size: tuple[int, int]
    size_sweep: tuple[int, ...] = ()
    width: float = 1.0


@dataclass(frozen=True)
class PerceptionSettings:
    seed: int
    test_seed_offset: int
    threads: int
    out_dir: str
    dataset_dir: str | None
    collect: DriveConfig
    cnn1: NetSettings
    cnn2: NetSettings


def _keys(where: str, spec: Any, allowed: tuple[str, ...]) -> Mapping:
    if not isinstance(spec, Mapping):
        raise ConfigError(f"{where}={spec!r} is invalid; expected a mapping with keys {', '.join(allowed)}")
    missing = [k for k in allowed if k not in spec]
    if missing:
        raise ConfigError(f"missing config key {where}.{missing[0]}")
    for key in spec:
        if key not in allowed:
            raise ConfigError(f"{where}.{key} is not known; allowed: {', '.join(allowed)}")
    return spec


def _int(where: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ConfigError(f"{where}={value!r} is invalid; expected an integer >= {low}")
    return value


def _size(where: str, value: Any) -> tuple[int, int]:
    if isinstance(value, str) or not isinstance(value, list | tuple) or len(value) != 2:
        raise ConfigError(f"{where}={value!r} is invalid; expected [height, width]")
    return _int(f"{where}[0]", value[0], 8), _int(f"{where}[1]", value[1], 8)


def _net(where: str, spec: Any, keys: tuple[str, ...]) -> NetSettings:
    spec = _keys(where, spec, keys)
    lr = spec["lr"]
    if isinstance(lr, bool) or not isinstance(lr, int | float) or not lr > 0:
        raise ConfigError(f"{where}.lr={lr!r} is invalid; expected a number > 0")
    for flag in ("balance", "augment"):
        if not isinstance(spec[flag], bool):
            raise ConfigError(f"{where}.{flag}={spec[flag]!r} is invalid; expected true or false")
    weights = spec["init_weights"]
    if weights is not None and not isinstance(weights, str):
        raise ConfigError(f"{where}.init_weights={weights!r} is invalid; expected null or a file path")
    sweep = spec.get("size_sweep") or ()
    if isinstance(sweep, str) or not isinstance(sweep, list | tuple):
        raise ConfigError(f"{where}.size_sweep={sweep!r} is invalid; expected a list of dataset sizes")
    sizes = tuple(_int(f"{where}.size_sweep[{i}]", s, 1) for i, s in enumerate(sweep))
    width = spec.get("width", 1.0)
    if isinstance(width, bool) or not isinstance(width, int | float) or not width > 0:
        raise ConfigError(f"{where}.width={width!r} is invalid; expected a number > 0")
    return NetSettings(
        dataset_size=_int(f"{where}.dataset_size", spec["dataset_size"], 1),
        test_size=_int(f"{where}.test_size", spec["test_size"], 1),
        epochs=_int(f"{where}.epochs", spec["epochs"], 0),
        lr=float(lr),
        batch_size=_int(f"{where}.batch_size", spec["batch_size"], 1),
        balance=spec["balance"],
        augment=spec["augment"],
        init_weights=weights,
        input_size=_size(f"{where}.input_size", spec["input_size"]),
        size_sweep=sizes,
        width=float(width),
    )


def parse_perception(spec: Any) -> PerceptionSettings:
    """Check the ``perception`` section; raise ConfigError naming the first bad key."""
    spec = _keys("perception", spec, _TOP_KEYS)
    collect = spec["collect"]
    if not isinstance(collect, Mapping):
        raise ConfigError(f"perception.collect={collect!r} is invalid; expected a mapping")
    known = DriveConfig.__dataclass_fields__
    for key in collect:
        if key not in known:
            raise ConfigError(f"perception.collect.{key} is not known; allowed: {', '.join(known)}")
    try:
        drive = DriveConfig(**{k: tuple(v) if k == "aim_distance" else v for k, v in collect.items()})
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc)) from exc
    out_dir, dataset_dir = spec["out_dir"], spec["dataset_dir"]
    if not isinstance(out_dir, str) or not out_dir:
        raise ConfigError(f"perception.out_dir={out_dir!r} is invalid; expected a folder name")
    if dataset_dir is not None and not isinstance(dataset_dir, str):
        raise ConfigError(f"perception.dataset_dir={dataset_dir!r} is invalid; expected null or a folder")
    return PerceptionSettings(
        seed=_int("perception.seed", spec["seed"], 0),
        test_seed_offset=_int("perception.test_seed_offset", spec["test_seed_offset"], 1),
        threads=_int("perception.threads", spec["threads"], 1),
        out_dir=out_dir,
        dataset_dir=dataset_dir,
        collect=drive,
        cnn1=_net("perception.cnn1", spec["cnn1"], _CNN1_KEYS),
        cnn2=_net("perception.cnn2", spec["cnn2"], _CNN2_KEYS),
    )
