"""What decides an evaluation's numbers besides checkpoint, seed and episodes: recorded, then compared on reuse.

Why: ``retest`` and ``algo_selection`` reuse a kept ``results.json`` instead of evaluating again. Reusing one
that ran another action selection, other env params, failure rules, configuration subset or suite setting (e.g.
``suite.gradient_steps``) would report it as this evaluation's result. Files written before the identity was
recorded are read as what they ran then: their action selection and env params if recorded, the mean policy,
the default failure rules, every configuration and the suite settings they list.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict
from typing import Any

from nrnh_torchrl.core.plain import plain
from nrnh_torchrl.evaluation.critic_guided import MEAN, ActionSelection
from nrnh_torchrl.evaluation.failures import FailureRules
from nrnh_torchrl.evaluation.suites import suite_settings


def _selection(recorded: Mapping) -> dict:
    """Only the kind for the plain policy: its other knobs do not change what it does."""
    return {"kind": "mean"} if recorded["kind"] == "mean" else dict(recorded)


def _settings(settings: Mapping) -> dict:
    # the thesis's values and labels are report text, not part of what ran
    return {k: v for k, v in settings.items() if k != "thesis"}


def _json(value: Any) -> Any:
    return json.loads(json.dumps(value))


def evaluation_identity(cfg: Mapping) -> dict:
    """The identity of evaluate.py config ``cfg`` (validated), as JSON would store it."""
    only = cfg.get("only")
    return _json({
        "action_selection": _selection(asdict(ActionSelection.from_cfg(cfg.get("action_selection")))),
        "env_params": plain(cfg.get("env_params")),
        "failures": asdict(FailureRules.from_cfg(cfg.get("failures"))),
        "only": None if only is None else list(only),
        "suite": _settings(suite_settings(cfg["suite"])),
    })


def recorded_identity(result: Mapping) -> dict:
    """The identity a ``results.json`` ran with, also for files from before it was recorded."""
    if "identity" in result:
        return result["identity"]
    return _json({
        "action_selection": _selection(result.get("action_selection", asdict(MEAN))),
        "env_params": result.get("env_params"),
        "failures": asdict(FailureRules()),
        "only": None,
        "suite": _settings(result.get("settings", {})),
    })
