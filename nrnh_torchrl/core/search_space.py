"""A hyperparameter search space written as data: training-config keys and the values Optuna may give them.

``search.space`` in a search preset (``conf/search/*.yaml``) maps each training-config key to one of

- ``{type: float, low: L, high: H, log: false}`` (``log: true`` samples on a log scale, L > 0),
- ``{type: int, low: L, high: H, step: 1}``,
- ``{type: categorical, choices: [...]}``; a choice is written into the Hydra override as it stands, so a list
  value is given as its override text: ``"[128,128]"``.

Each sampled value becomes one Hydra override of ``train.py`` (``algo.actor_lr=0.00042``), so a trial is an ordinary
training run and the best trial's command line is printed ready to rerun.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig, OmegaConf

from nrnh_torchrl.core.errors import ConfigError

PARAM_TYPES = ("float", "int", "categorical")
_MISSING = object()


@dataclass(frozen=True)
class Param:
    """One searched key and its range."""

    key: str
    kind: str
    low: float | None = None
    high: float | None = None
    log: bool = False
    step: int = 1
    choices: tuple = ()

    def suggest(self, trial: Any) -> Any:
        """Optuna's value for this key in ``trial``."""
        if self.kind == "float":
            return trial.suggest_float(self.key, self.low, self.high, log=self.log)
        if self.kind == "int":
            return trial.suggest_int(self.key, int(self.low), int(self.high), step=self.step, log=self.log)
        return trial.suggest_categorical(self.key, list(self.choices))

    def first(self) -> Any:
        """A value inside the range (its low end, or the first choice): what start-up validation composes."""
        return self.choices[0] if self.kind == "categorical" else (int(self.low) if self.kind == "int" else self.low)

    def override(self, value: Any) -> str:
        """The Hydra override that sets this key to ``value``."""
        if isinstance(value, bool):
            value = str(value).lower()
        return f"{self.key}={value}"


def _number(key: str, spec: Mapping, name: str) -> float:
    value = spec.get(name, _MISSING)
    if value is _MISSING or isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"search.space.{key}.{name}={None if value is _MISSING else value!r} is invalid; "
                          f"expected a number")
    return float(value)


def parse_param(key: str, spec: Any) -> Param:
    """One ``search.space`` entry as a :class:`Param`; ConfigError naming the bad field otherwise."""
    if not isinstance(spec, Mapping):
        raise ConfigError(f"search.space.{key}={spec!r} is invalid; expected a mapping with type: "
                          f"{' | '.join(PARAM_TYPES)}")
    kind = spec.get("type")
    if kind not in PARAM_TYPES:
        raise ConfigError(f"search.space.{key}.type={kind!r} is not known; allowed: {', '.join(PARAM_TYPES)}")
    if kind == "categorical":
        choices = spec.get("choices")
        if not isinstance(choices, list | tuple) or not choices:
            raise ConfigError(f"search.space.{key}.choices={choices!r} is invalid; expected a non-empty list")
        bad = [c for c in choices if not isinstance(c, str | int | float | bool) and c is not None]
        if bad:
            raise ConfigError(f"search.space.{key}.choices holds {bad[0]!r}; allowed: strings, numbers, booleans "
                              f"(write a list value as its override text, e.g. \"[128,128]\")")
        return Param(key, kind, choices=tuple(choices))
    low, high = _number(key, spec, "low"), _number(key, spec, "high")
    if low > high:
        raise ConfigError(f"search.space.{key}: low={low:g} > high={high:g}; expected low <= high")
    log = spec.get("log", False)
    if not isinstance(log, bool):
        raise ConfigError(f"search.space.{key}.log={log!r} is invalid; expected true or false")
    if log and low <= 0:
        raise ConfigError(f"search.space.{key}.low={low:g} is invalid with log: true; expected low > 0")
    step = spec.get("step", 1)
    if kind == "int":
        if not (low.is_integer() and high.is_integer()):
            raise ConfigError(f"search.space.{key}: low={low:g}, high={high:g} are invalid for type: int; expected "
                              f"integers")
        if isinstance(step, bool) or not isinstance(step, int) or step < 1:
            raise ConfigError(f"search.space.{key}.step={step!r} is invalid; expected an integer >= 1")
    unknown = sorted(set(spec) - {"type", "low", "high", "log", "step"})
    if unknown:
        raise ConfigError(f"search.space.{key}: unknown field(s) {unknown}; allowed: type, low, high, log, step")
    return Param(key, kind, low, high, log, int(step))


def _flat(space: Mapping, prefix: str = "") -> dict[str, Any]:
    """Nested entries as dotted keys: ``+search.space.algo.tau={type: float, ...}`` on the command line nests."""
    out: dict[str, Any] = {}
    for key, spec in space.items():
        name = f"{prefix}{key}"
        if isinstance(spec, Mapping) and "type" not in spec and spec and all(isinstance(v, Mapping) for v in
                                                                             spec.values()):
            out |= _flat(spec, f"{name}.")
        else:
            out[name] = spec
    return out


def parse_space(space: Mapping | None) -> list[Param]:
    """Every entry of ``search.space`` parsed (nested mappings read as dotted keys); ConfigError on an empty space
    or a bad entry."""
    if not space:
        raise ConfigError("search.space is empty; expected at least one key to search (see conf/search/)")
    return [parse_param(key, spec) for key, spec in _flat(space).items()]


def check_keys(params: list[Param], train_cfg: DictConfig, base: list[str]) -> None:
    """Every searched key names a value of the training config composed from ``base``; ConfigError otherwise,
    naming the key and the keys its parent holds."""
    for p in params:
        if OmegaConf.select(train_cfg, p.key, default=_MISSING, throw_on_missing=False) is not _MISSING:
            continue
        parent, _, leaf = p.key.rpartition(".")
        node = OmegaConf.select(train_cfg, parent, default=None) if parent else train_cfg
        siblings = sorted(str(k) for k in node.keys()) if isinstance(node, DictConfig) else []
        where = f"{parent}." if parent else ""
        allowed = ", ".join(f"{where}{k}" for k in siblings[:12]) or "keys of the training config"
        raise ConfigError(f"search.space key {p.key!r} is not a key of the training config composed from "
                          f"{' '.join(base) or 'the defaults'}; allowed here: {allowed}")
