"""Rehearsal in the curriculum (not in the thesis): a later stage trains partly on the scenes of earlier stages.

The stage-6 agent of the stages 3-6 run forgot stage 1 (README, "Curriculum stages 3-6"). With
``curriculum.rehearsal.fraction = f`` a stage's training episodes come from earlier stages with probability f,
split evenly among them, and from the stage itself otherwise. The gate still evaluates the stage's own env, so
its decisions mean what they mean without rehearsal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from nrnh_torchrl.core.errors import ConfigError

MIXTURE_ID = "SphereNavMixture-v0"


def rehearsed_stages(cur: Mapping, stage: str) -> list[str]:
    """The stages ``stage`` rehearses: ``rehearsal.stages`` if given, else every stage listed before it."""
    reh = cur.get("rehearsal") or {}
    names = list(cur["stages"])
    chosen = reh.get("stages")
    if chosen is None:
        return names[: names.index(stage)] if stage in names else []
    if isinstance(chosen, str):
        chosen = [chosen]
    for name in chosen:
        if name not in cur["stages"]:
            raise ConfigError(f"curriculum.rehearsal.stages names {name!r}; known stages: {', '.join(names)}")
    return [name for name in chosen if name != stage]


def rehearsal_fraction(cur: Mapping) -> float:
    reh = cur.get("rehearsal") or {}
    f = reh.get("fraction", 0.0)
    if isinstance(f, bool) or not isinstance(f, int | float) or not 0.0 <= f < 1.0:
        raise ConfigError(f"curriculum.rehearsal.fraction={f!r} is invalid; allowed: a number in [0, 1)")
    return float(f)


def training_env_config(cur: Mapping, stage: str) -> Mapping[str, Any]:
    """The env config ``stage`` trains on: its own, or a mixture with the stages it rehearses."""
    own = cur["stages"][stage]
    f = rehearsal_fraction(cur)
    earlier = rehearsed_stages(cur, stage)
    if f == 0.0 or not earlier:
        return own
    members = [stage, *earlier]
    for name in members:
        if cur["stages"][name].get("id") != "SphereNav-v0":
            raise ConfigError(f"curriculum.rehearsal mixes SphereNav stages only; stage {name!r} has env id "
                              f"{cur['stages'][name].get('id')!r}")
    weights = [1.0 - f] + [f / len(earlier)] * len(earlier)
    return {
        **{k: v for k, v in own.items() if k != "params"},
        "name": f"{own.get('name', stage)}+rehearsal",
        "id": MIXTURE_ID,
        "params": {"members": [dict(cur["stages"][n].get("params") or {}) for n in members], "weights": weights},
    }
