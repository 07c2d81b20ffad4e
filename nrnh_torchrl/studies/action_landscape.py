"""How the twin critics rank actions where an evaluated SAC agent failed: is the actor or the critic stuck?

    python -m nrnh_torchrl.studies.action_landscape <evaluate.py trained_env folder> [--failure freezing_timeout]
                                                       [--directions 32] [--out DIR]

Each failed episode of the kind asked for is replayed from its reset seed with the same policy. At its start and
at its last decision (the state before its final step), min(Q1, Q2) is evaluated over a grid of actions
(``directions`` headings at 0.25, 0.5 and 1 of full force). Per state: the actor's action and its norm, Q at
it, the best grid action and its gain over the actor's, the range of Q over the grid, the clearance (shortest
lidar range) and the goal distance. A flat grid with the actor at zero force says that the critics barely tell
actions apart there, so SAC's entropy term, largest at the squashed Gaussian's centre, decides; a large gain
says the actor missed an action the critics prefer.
Writes ``action_landscape.md`` and ``.csv``.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.envs import gym_unwrapped
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.batched import episode_seeds
from nrnh_torchrl.evaluation.compose import evaluate_config
from nrnh_torchrl.evaluation.critic_guided import ActionSelection, CriticGuidedPolicy
from nrnh_torchrl.evaluation.direct import DirectPolicy
from nrnh_torchrl.evaluation.failures import FAILURE_KINDS
from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent
from nrnh_torchrl.evaluation.report import actions_line, fmt, md_table, write_md_csv
from nrnh_torchrl.evaluation.suites import expand_suite

MAGNITUDES = (0.25, 0.5, 1.0)


def action_grid(directions: int) -> torch.Tensor:
    """[directions · 3, 2] actions: evenly spaced headings at each of :data:`MAGNITUDES`."""
    if isinstance(directions, bool) or not isinstance(directions, int) or directions < 1:
        raise ConfigError(f"directions={directions!r} is invalid; allowed: an integer >= 1")
    angle = torch.arange(directions, dtype=torch.float32) * (2 * math.pi / directions)
    unit = torch.stack([torch.cos(angle), torch.sin(angle)], -1)
    return torch.cat([m * unit for m in MAGNITUDES])


def landscape(critic: CriticGuidedPolicy, act: DirectPolicy, obs: np.ndarray, grid: torch.Tensor) -> dict:
    """The critics' view of the actions at one raw observation, beside the action ``act`` takes there (the
    observation is a NumPy array; ``act`` normalises it as evaluation does)."""
    x = torch.as_tensor(obs, dtype=torch.float32)
    if act.loc is not None:
        x = (x - act.loc) / act.scale
    action = torch.as_tensor(act(obs), dtype=torch.float32)
    q_actor = float(critic.candidate_values(x, action[None])[0])
    q_grid = critic.candidate_values(x, grid)
    best = int(q_grid.argmax())
    return {"action_norm": float(action.norm()), "q_actor": q_actor, "q_best": float(q_grid[best]),
            "best_action": [round(float(v), 3) for v in grid[best]], "gain": float(q_grid[best]) - q_actor,
            "q_range": float(q_grid.max() - q_grid.min())}


def cylinder_clearance(env: Any, position: Sequence[float]) -> float | None:
    """Distance from the robot's centre to the nearest moving cylinder's surface now; None without cylinders.

    Comparable with the lidar clearance (also centre to surface): where the two agree, the nearest obstacle is
    a moving cylinder, which tells a robot waiting for it from one stuck in front of a box.
    """
    layout = env.layout
    if layout is None or not layout.cylinders:
        return None
    xy = np.asarray(layout.motion.positions(), dtype=np.float64)
    radii = np.array([c.radius for c in layout.cylinders])
    return float((np.hypot(*(xy - np.asarray(position, dtype=np.float64)).T) - radii).min())


def _where(info: Mapping, env: Any) -> dict:
    """Where the state is: position, clearance (shortest lidar range), goal distance, moving-cylinder clearance."""
    return {"position": [round(float(v), 4) for v in info["position"]], "clearance": float(info["min_lidar"]),
            "goal_distance": float(info["goal_distance"]),
            "cylinder_clearance": cylinder_clearance(env, info["position"])}


def _failed(result: Mapping, failure: str) -> tuple[Mapping, list[Mapping]]:
    if failure not in FAILURE_KINDS:
        raise ConfigError(f"failure={failure!r} is invalid; allowed: {', '.join(FAILURE_KINDS)}")
    if result.get("suite") != "trained_env" or len(result["configurations"]) != 1:
        raise ConfigError(f"action_landscape reads a suite=trained_env result (one configuration); this one is "
                          f"suite {result.get('suite')!r} with {len(result['configurations'])} configurations")
    (config,) = result["configurations"]
    return config, [e for e in config["episodes"] if e["failure"] == failure]


def _load(result_dir: Path) -> dict:
    path = Path(result_dir) / "results.json"
    if not path.is_file():
        raise ConfigError(f"{result_dir} has no results.json; run evaluate.py suite=trained_env there first")
    return json.loads(path.read_text())


def probe(result_dir: Path, failure: str = "freezing_timeout", directions: int = 32) -> list[dict]:
    """One row per (failed episode, start or end) of the evaluation in ``result_dir``."""
    return _probe(_load(result_dir), failure, directions)


def _probe(result: Mapping, failure: str, directions: int) -> list[dict]:
    config, episodes = _failed(result, failure)
    grid = action_grid(directions)
    ckpt = resolve_checkpoint(result["checkpoint"])
    selection = ActionSelection.from_cfg(result.get("action_selection"))
    suite = expand_suite(evaluate_config("trained_env", [])["suite"], int(result["seed"]), int(config["n"]),
                         env_params=result.get("env_params"), checkpoint_env=ckpt.config["env"])
    (entry,) = suite.entries  # the env the evaluation ran, env_params included
    agent = restore_agent(ckpt, entry.env, entry.seed, selection=selection)
    rows = []
    try:
        width = agent.env.action_spec.shape[-1]
        if width != grid.shape[-1]:
            raise ConfigError(f"action_landscape's grid is of planar forces (2 action dims); {ckpt.path} acts "
                              f"with {width}")
        critic = CriticGuidedPolicy(agent.parts, ActionSelection(kind="critic"))
        act, env = DirectPolicy.for_env(agent.policy, agent.env), gym_unwrapped(agent.env)
        seeds = episode_seeds(entry.seed, int(config["n"]))
        with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
            for episode in episodes:
                obs, info = env.reset(seed=seeds[episode["index"]])
                if not isinstance(obs, np.ndarray):
                    raise ConfigError(f"action_landscape needs a flat observation vector; {ckpt.path}'s env "
                                      f"returns {type(obs).__name__}")
                rows.append({"episode": episode["index"], "at": "start", **_where(info, env),
                             **landscape(critic, act, obs, grid)})
                for _ in range(int(episode["length"]) - 1):
                    obs, _, _, _, info = env.step(act(obs))
                rows.append({"episode": episode["index"], "at": "end", **_where(info, env),
                             **landscape(critic, act, obs, grid)})
    finally:
        agent.env.close()
    return rows


def _nearest_is_cylinder(row: Mapping) -> bool:
    """Whether the shortest lidar range is (within 5 cm) the moving cylinder's."""
    gap = row.get("cylinder_clearance")
    return gap is not None and gap <= row["clearance"] + 0.05


def summary_rows(rows: Sequence[Mapping]) -> list[list[object]]:
    """Medians over episodes at the start and at the end, and how often the actor pushed with < 0.05 force."""
    out = []
    for at in ("start", "end"):
        sel = [r for r in rows if r["at"] == at]
        if sel:
            med = {k: statistics.median(r[k] for r in sel)
                   for k in ("action_norm", "q_actor", "gain", "q_range", "clearance", "goal_distance")}
            still = sum(r["action_norm"] < 0.05 for r in sel)
            gaps = [r["cylinder_clearance"] for r in sel if r.get("cylinder_clearance") is not None]
            by_cylinder = sum(_nearest_is_cylinder(r) for r in sel)
            out.append([at, len(sel), f"{still} / {len(sel)}", fmt(med["action_norm"], 2), fmt(med["q_actor"], 1),
                        fmt(med["q_range"], 2), fmt(med["gain"], 2), fmt(med["clearance"], 2),
                        fmt(med["goal_distance"], 2), fmt(statistics.median(gaps), 2) if gaps else "–",
                        f"{by_cylinder} / {len(sel)}"])
    return out


def report(result_dir: Path, failure: str = "freezing_timeout", directions: int = 32,
           out_dir: Path | None = None) -> dict[str, Path]:
    result = _load(result_dir)
    rows = _probe(result, failure, directions)
    if not rows:
        raise ConfigError(f"{result_dir}: no episode failed as {failure!r}")
    header = ["state", "episodes", "actor force < 0.05", "actor force, median", "Q at the actor's action, median",
              "Q range over the grid, median", "best grid action's gain, median", "clearance (m), median",
              "goal distance (m), median", "moving-cylinder clearance (m), median", "nearest is the cylinder"]
    detail = [[r["episode"], r["at"], fmt(r["action_norm"], 2), fmt(r["q_actor"], 2), fmt(r["q_best"], 2),
               r["best_action"], fmt(r["gain"], 2), fmt(r["q_range"], 2), fmt(r["clearance"], 2),
               fmt(r["goal_distance"], 2), fmt(r.get("cylinder_clearance"), 2)] for r in rows]
    text = "\n".join([f"# Action landscape of the {failure} episodes of `{result_dir}`", "",
                      f"min(Q1, Q2) over {directions * len(MAGNITUDES)} grid actions ({directions} headings at "
                      f"{', '.join(map(str, MAGNITUDES))} of full force), at each episode's start and last "
                      f"decision. The actor's action is the one the evaluated policy took "
                      f"({actions_line(result)}).", "",
                      *md_table(header, summary_rows(rows)), "",
                      *md_table(["episode", "state", "actor force", "Q actor", "Q best", "best action", "gain",
                                 "Q range", "clearance", "goal distance", "cylinder clearance"], detail), ""])
    flat = [{**r, "best_action": " ".join(map(str, r["best_action"])), "position": " ".join(map(str, r["position"]))}
            for r in rows]
    return write_md_csv(Path(out_dir) if out_dir is not None else Path(result_dir), "action_landscape", text, flat)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("result_dir", type=Path, help="an evaluate.py suite=trained_env output folder")
    parser.add_argument("--failure", default="freezing_timeout", help="failure kind to probe (failures.py)")
    parser.add_argument("--directions", type=int, default=32, help="headings in the action grid")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: result_dir)")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: report(args.result_dir, args.failure, args.directions, args.out))


if __name__ == "__main__":
    sys.exit(main())
