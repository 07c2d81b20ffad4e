"""``evaluate.py suite=robustness_car checkpoint=zoo:<car agent>``: the NRNH-AR car under graded perturbations.

The shipped tri-fold agent drives with CNN2 in the loop, so camera perturbations reach the classifier exactly as
they would on the robot; every configuration replays the same episodes (``same_episodes``). The result has the
layout of every suite's ``results.json`` and the same report and figures (per axis: where success falls below
90 % and 50 % of the unperturbed rate, ``nrnh_torchrl/evaluation/robustness.py``).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Mapping
from pathlib import Path

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.evaluation.report import write_report
from nrnh_torchrl.evaluation.suites import expand_suite
from nrnh_torchrl.nrnh.trifold import evaluate_saved_agent
from nrnh_torchrl.zoo.agents import load_entry
from nrnh_torchrl.zoo.manifest import entry as zoo_entry
from nrnh_torchrl.zoo.manifest import is_zoo

CAR_ENV_ID = "CarSearch-v0"


def is_car_agent(target: object) -> bool:
    """True for ``zoo:<name>`` of a shipped tri-fold car agent."""
    return isinstance(target, str) and is_zoo(target) and zoo_entry(target).kind == "trifold"


def run_car_suite(cfg: Mapping, out_dir: Path) -> dict:
    """Run an evaluate-kind suite on a shipped car agent; write results.json, report.md and the figures."""
    target = str(cfg["checkpoint"])
    if not is_car_agent(target):
        raise CheckpointError(f"checkpoint={target}: suite {cfg['suite'].get('name')} on the car takes a shipped "
                              "tri-fold agent (checkpoint=zoo:<name>); pack a trained run first with "
                              "python -m nrnh_torchrl.zoo add <name> --run <run dir> --kind trifold ...")
    found = zoo_entry(target)
    state, _, cnn2 = load_entry(found)
    suite = expand_suite(cfg["suite"], cfg["seed"], cfg.get("episodes"), cfg.get("only"), cfg.get("env_params"),
                         checkpoint_env=state["config"]["env"])
    if suite.kind != "evaluate":
        raise ConfigError(f"suite={suite.name} (kind {suite.kind}) is invalid for a car agent; allowed: suites of "
                          "kind evaluate")
    for e in suite.entries:
        if e.env.get("id") != CAR_ENV_ID:
            raise ConfigError(f"checkpoint={target} is a car agent (env {CAR_ENV_ID}); suite {suite.name}'s "
                              f"configuration {e.id} builds env {e.env.get('id')!r}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t0, rows = time.perf_counter(), []
    for e in suite.entries:
        t1 = time.perf_counter()
        stats = evaluate_saved_agent({**state, "config": {**state["config"], "env": e.env}}, cnn2, suite.episodes,
                                     e.seed)
        rows.append({"id": e.id, "axis": e.axis, "seed": e.seed, "params": e.params, "description": e.description,
                     "value": e.value, "thesis": e.thesis, **stats, "wall_time_s": time.perf_counter() - t1})
    result = {
        "suite": suite.name, "kind": suite.kind, "checkpoint": target, "checkpoint_frames": found.record["frames"],
        "trained_env": state["config"]["env"]["name"], "algo": state["config"]["algo"]["name"],
        "seed": cfg["seed"], "agent_seed": int(state["config"]["seed"]), "episodes": suite.episodes, "workers": 1,
        "wall_time_s": time.perf_counter() - t0, "settings": suite.settings, "configurations": rows,
        "env_params": cfg.get("env_params"), "cnn2_in_loop": True,
    }
    tmp = out_dir / "results.json.tmp"
    tmp.write_text(json.dumps(result, indent=1) + "\n")
    os.replace(tmp, out_dir / "results.json")
    write_report(result, out_dir)
    if cfg.get("plots", True):
        from nrnh_torchrl.evaluation.plots import suite_plots  # matplotlib only when figures are wanted

        suite_plots(result, out_dir, 0)
    return result
