"""Expand a suite config (``conf/suite/*.yaml``) into concrete, seeded env configurations.

Evaluation seeds (thesis §3.5.5: evaluation seeds separate from training seeds). Training uses the run seed
``s``, ``s + k·7919`` (curriculum stage k) and ``s + eval.seed_offset`` (1 000 003) for its periodic
evaluations: all far below ``EVAL_SEED_BASE`` for any run seed below 10⁸. An evaluation seed is

    EVAL_SEED_BASE + base_seed·10 000 + suite_slot·1000 + phase·200 + index

with ``index`` the configuration's row in its table (Table 7 or 8), ``suite_slot`` 0 for Table 7, 1 for
Table 8, 2 for the checkpoint's own env, 3 for the unseen envs, 4 for the curriculum stages and 5 for the
robustness suites (up to 9), and ``phase`` 0 for evaluation, 1 for the fresh seeds after
warm-up and 2 for the warm-up training env. Each configuration thus has its own stream of starts and
layouts; a warm-up configuration's "before" episodes are those of its zero-shot configuration, and the
episodes inside one configuration differ because each is reset with its own seed drawn from the configuration's
(``evaluation.batched.episode_seeds``).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.plain import plain

EVAL_SEED_BASE = 1_000_000_000
MAX_BASE_SEED = 100_000
PHASES = {"evaluate": 0, "after_warm_up": 1, "warm_up_training": 2}
KINDS = ("evaluate", "warm_up")
REPLAY_STARTS = ("empty", "filled")


def configuration_seed(base_seed: int, slot: int, index: int, phase: str = "evaluate") -> int:
    """The seed of one configuration's episodes (see the module docstring)."""
    if isinstance(base_seed, bool) or not isinstance(base_seed, int) or not 0 <= base_seed < MAX_BASE_SEED:
        raise ConfigError(f"seed={base_seed!r} is invalid; allowed: an integer in [0, {MAX_BASE_SEED})")
    if not 0 <= slot < 10 or not 0 <= index < 200 or phase not in PHASES:
        raise ConfigError(f"no evaluation seed for slot={slot}, index={index}, phase={phase!r}")
    return EVAL_SEED_BASE + base_seed * 10_000 + slot * 1000 + PHASES[phase] * 200 + index


@dataclass(frozen=True)
class SuiteEntry:
    """One configuration: its id, the env config to build, its seeds and the thesis's numbers for it."""

    id: str
    axis: str
    env: dict
    seed: int
    params: dict
    description: str = ""
    value: float | None = None
    thesis: dict = field(default_factory=dict)
    source: str | None = None
    after_seed: int | None = None
    train_seed: int | None = None


@dataclass(frozen=True)
class Suite:
    """A suite ready to run: entries in table order, episodes per entry and the suite-level settings."""

    name: str
    kind: str
    episodes: int
    entries: tuple[SuiteEntry, ...]
    settings: dict



def entry_env(base: Mapping, entry_id: str, params: Mapping, extra: Mapping | None = None) -> dict:
    """The base env config with ``params`` (then the global ``extra`` params) written over its params."""
    env = copy.deepcopy(dict(base))
    env["params"] = {**dict(env.get("params") or {}), **dict(params), **dict(extra or {})}
    env["name"] = f"{base.get('name', 'env')}:{entry_id}"
    return env


def _set_param(params: Mapping, dotted: str, value: object) -> dict:
    """``params`` with ``dotted`` (``n_dynamic``, or ``perturb.lidar_noise_m`` for a nested option) set to value."""
    head, _, rest = dotted.partition(".")
    out = dict(params)
    out[head] = _set_param(dict(out.get(head) or {}), rest, value) if rest else value
    return out


def _table_rows(suite: Mapping) -> list[tuple[str, str, dict, str, float | None]]:
    """(id, axis, params, description, swept value) of every configuration, in table order: the swept axes
    first, then the listed configurations (a suite may have either or both)."""
    rows = []
    for axis, spec in (suite.get("axes") or {}).items():
        for value in spec["values"]:
            rid = f"{spec['prefix']}-{spec['format'].format(value)}"
            rows.append((rid, axis, _set_param(suite["fixed"], spec["param"], value), spec.get("label", axis), value))
    rows += [(cid, row["axis"], dict(row["params"]), row.get("description", ""), None)
             for cid, row in (suite.get("configurations") or {}).items()]
    return rows


def _select(ids: Sequence[str], only: Sequence[str] | None, suite: str) -> set[str]:
    if only is None:
        return set(ids)
    unknown = [i for i in only if i not in ids]
    if unknown:
        raise ConfigError(f"only={list(only)!r}: {', '.join(unknown)} not in suite {suite!r}; "
                          f"allowed: {', '.join(ids)}")
    return set(only)


def _episodes(suite: Mapping, episodes: int | None) -> int:
    n = suite.get("episodes") if episodes is None else episodes
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ConfigError(f"episodes={n!r} is invalid; allowed: an integer >= 1 or null (the suite's default)")
    return n


def _thesis(suite: Mapping, entry_id: str) -> dict:
    thesis = suite.get("thesis") or {}
    row = dict((thesis.get("results") or {}).get(entry_id) or {})
    return {**row, "n": thesis.get("n")} if row else {}


def _evaluate_suite(suite: Mapping, seed: int, only: Sequence[str] | None, extra: Mapping | None) -> list[SuiteEntry]:
    rows = _table_rows(suite)
    if not isinstance(suite.get("base"), Mapping):
        raise ConfigError(f"suite.base={suite.get('base')!r} is invalid; allowed: an env config or 'checkpoint'")
    keep = _select([r[0] for r in rows], only, suite["name"])
    slot = int(suite.get("seed_slot", 0))
    # ``same_episodes``: every configuration replays one set of episodes (seeds), so they compare paired
    same = bool(suite.get("same_episodes", False))
    return [
        SuiteEntry(id=rid, axis=axis, env=entry_env(suite["base"], rid, params, extra),
                   seed=configuration_seed(seed, slot, 0 if same else k), params=params, description=desc,
                   value=value,
                   thesis=_thesis(suite, rid))
        for k, (rid, axis, params, desc, value) in enumerate(rows) if rid in keep
    ]


def _warm_up_suite(suite: Mapping, seed: int, only: Sequence[str] | None, extra: Mapping | None) -> list[SuiteEntry]:
    if suite.get("replay_start") not in REPLAY_STARTS:
        raise ConfigError(f"suite.replay_start={suite.get('replay_start')!r} is invalid; "
                          f"allowed: {', '.join(REPLAY_STARTS)}")
    for key in ("gradient_steps", "fill_frames", "frames_per_batch"):
        if isinstance(suite[key], bool) or not isinstance(suite[key], int) or suite[key] < 1:
            raise ConfigError(f"suite.{key}={suite[key]!r} is invalid; allowed: an integer >= 1")
    source = suite["source"]
    source_rows = {r[0]: (k, r) for k, r in enumerate(_table_rows(source))}
    keep = _select(list(suite["configurations"]), only, suite["name"])
    slot = int(source.get("seed_slot", 0))
    out = []
    for wid, spec in suite["configurations"].items():
        if spec["from"] not in source_rows:
            raise ConfigError(f"suite.configurations.{wid}.from={spec['from']!r} is not a configuration of "
                              f"suite {source['name']!r}; allowed: {', '.join(source_rows)}")
        if wid not in keep:
            continue
        k, (_, axis, params, desc, value) = source_rows[spec["from"]]
        out.append(SuiteEntry(
            id=wid, axis=axis, env=entry_env(source["base"], wid, params, extra),
            seed=configuration_seed(seed, slot, k), params=params, description=f"{spec['from']}: {desc}",
            value=value, thesis=_thesis(suite, wid),
            source=spec["from"], after_seed=configuration_seed(seed, slot, k, "after_warm_up"),
            train_seed=configuration_seed(seed, slot, k, "warm_up_training"),
        ))
    return out


def expand_suite(
    suite_cfg: Mapping,
    seed: int,
    episodes: int | None = None,
    only: Sequence[str] | None = None,
    env_params: Mapping | None = None,
    checkpoint_env: Mapping | None = None,
) -> Suite:
    """Concrete entries of a suite; ``only`` restricts them, ``env_params`` is written into every env's params.

    ``suite.base: checkpoint`` means the env the checkpoint was trained on (``checkpoint_env``).
    """
    suite = plain(suite_cfg)
    if suite.get("base") == "checkpoint" and checkpoint_env is not None:
        suite["base"] = plain(checkpoint_env)
    kind = suite.get("kind")
    if kind not in KINDS:
        raise ConfigError(f"suite.kind={kind!r} (suite {suite.get('name')!r}) is invalid; allowed: {', '.join(KINDS)}")
    build = _evaluate_suite if kind == "evaluate" else _warm_up_suite
    entries = build(suite, seed, None if only is None else list(only), plain(env_params))
    return Suite(name=suite["name"], kind=kind, episodes=_episodes(suite, episodes), entries=tuple(entries),
                 settings=suite_settings(suite))


def suite_settings(suite_cfg: Mapping) -> dict:
    """Suite-level settings for the runner and the report: warm-up knobs, stress axes, the thesis's axis summary."""
    suite = plain(suite_cfg)
    settings = {k: v for k, v in suite.items() if k not in ("base", "source", "configurations", "thesis")}
    settings["thesis"] = {k: v for k, v in (suite.get("thesis") or {}).items() if k != "results"}
    return settings
