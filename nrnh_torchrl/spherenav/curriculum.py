"""The gated curriculum (thesis §3.4): one agent trained through the stages of ``curriculum.order``.

Weights always carry from stage to stage; the replay buffer, the observation statistics and SAC's
entropy coefficient carry or reset by ``curriculum.carry`` (the published code reset all three). Every
gate evaluation and decision goes to ``gate_log.csv`` / ``gate_log.json``; each stage checkpoints into
``<run dir>/<stage>/checkpoints`` and ``curriculum_state.json`` records finished stages, so
``resume=<run dir>`` continues mid-stage. ``curriculum.start_from`` forks a curriculum: its first stage starts from
a finished stage's agent, handed over as at a stage boundary.
"""

from __future__ import annotations

import copy
import csv
import json
import logging
import math
import os
from collections.abc import Mapping
from pathlib import Path

import torch
from omegaconf import DictConfig, OmegaConf

from envs.perturb.config import unperturbed
from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.algorithms.base import AlgorithmParts
from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.config_check import check_config, learner_device
from nrnh_torchrl.core.device import module_device
from nrnh_torchrl.core.envs import make_env, obs_normalizer, reward_term_names
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.learner import Learner, set_threads
from nrnh_torchrl.core.offpolicy import OffPolicyPhase, load_replay, make_replay
from nrnh_torchrl.core.rng import seed_everything
from nrnh_torchrl.core.run_logger import hydra_run_dir, make_logger, refuse_occupied_run_dir, run_lock
from nrnh_torchrl.core.summary import write_summary
from nrnh_torchrl.evaluation.report import ci_text, fmt, md_table
from nrnh_torchrl.spherenav.gate import Gate, GateDecision
from nrnh_torchrl.spherenav.rehearsal import training_env_config

log = logging.getLogger(__name__)
STATE_FILE = "curriculum_state.json"
STAGE_SEED_STRIDE = 7919


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _write_json(path: Path, obj: object) -> None:
    _write_text(path, json.dumps(obj, indent=2) + "\n")


class GateLog:
    """Every gate evaluation with its decision and reason, as CSV and JSON, rewritten after each entry."""

    FIELDS = ("stage", "stage_frames", "total_frames", "success_rate", "success_lo", "success_hi",
              "collision_rate", "timeout_rate", "mean_return", "decision", "reason")

    def __init__(self, run_dir: Path, rows: list[dict] | None = None) -> None:
        self.run_dir = run_dir
        self.rows = list(rows or [])

    def add(self, stage: str, frames: int, total: int, ev: Mapping, decision: GateDecision) -> None:
        lo, hi = ev["success_ci"]
        self.rows.append({
            "stage": stage, "stage_frames": frames, "total_frames": total,
            "success_rate": ev["success_rate"], "success_lo": lo, "success_hi": hi,
            "collision_rate": ev["collision_rate"], "timeout_rate": ev["timeout_rate"],
            "mean_return": ev["mean_return"], "decision": decision.decision, "reason": decision.reason,
        })
        _write_json(self.run_dir / "gate_log.json", self.rows)
        tmp = self.run_dir / "gate_log.csv.tmp"
        with open(tmp, "w", newline="") as fh:
            writer = csv.DictWriter(fh, fieldnames=self.FIELDS)
            writer.writeheader()
            writer.writerows(self.rows)
        os.replace(tmp, self.run_dir / "gate_log.csv")


def scaled_budget(cur: Mapping, stage: str) -> tuple[int, int, int]:
    """(min frames, max frames, gate period) of a stage after ``budget_scale``; at least one batch each."""
    scale = float(cur["budget_scale"])
    if not scale > 0:
        raise ConfigError(f"curriculum.budget_scale={scale!r} is invalid; expected a number > 0")
    if stage not in cur["budgets"]:
        raise ConfigError(f"curriculum.budgets has no entry for {stage!r}; it has: {', '.join(cur['budgets'])}")
    lo, hi = cur["budgets"][stage]
    if not 0 <= lo <= hi:
        raise ConfigError(f"curriculum.budgets.{stage}={[lo, hi]!r} is invalid; expected 0 <= min <= max")
    every = max(1, math.ceil(float(cur["gate"]["every_frames"]) * scale))
    return math.ceil(lo * scale), max(1, math.ceil(hi * scale)), every


def receives_hand_over(cur: Mapping, stage: str) -> bool:
    """Whether ``stage`` starts from a trained agent: every stage after the first, and the first of a fork."""
    return stage != cur["order"][0] or bool(cur.get("start_from"))


def stage_config(plain: Mapping, stage: str) -> dict:
    """The single-phase config one stage trains with: its env, its budget and the gate's evaluation sizes."""
    cur = plain["curriculum"]
    _, hi, every = scaled_budget(cur, stage)
    cfg = copy.deepcopy(dict(plain))
    if receives_hand_over(cur, stage):
        # the weights carry over: later stages explore with the policy instead of random actions
        cfg["train"]["init_random_frames"] = int(cur.get("later_init_random_frames", 0))
    cfg["env"] = cur["stages"][stage]
    cfg["train"]["total_frames"] = hi
    cfg["eval"]["every_frames"] = every
    cfg["eval"]["episodes"] = int(cur["gate"]["episodes"])
    cfg["eval"]["final_episodes"] = int(cur["gate"]["episodes"])
    return cfg


def reset_entropy(parts: AlgorithmParts, alpha_init: float) -> None:
    """Put SAC's temperature back to its initial value and forget its optimiser state."""
    log_alpha = getattr(parts.loss, "log_alpha", None)
    if log_alpha is None:
        return
    with torch.no_grad():
        log_alpha.fill_(math.log(alpha_init))
    if "alpha" in parts.groups:
        parts.groups["alpha"].optimizer.state.clear()


def start_checkpoint(start_from: str | None) -> Path | None:
    """``curriculum.start_from``: a checkpoint file, or a stage / run folder whose newest good checkpoint is used."""
    if not start_from:
        return None
    path = Path(start_from).expanduser()
    if path.is_dir():
        found = CheckpointManager(path).latest_good()
        if found is None:
            raise CheckpointError(f"curriculum.start_from={path}: no loadable checkpoint in it; give a finished "
                                  "stage's folder (e.g. <run dir>/stage1) or one of its checkpoint files")
        return found[0]
    if not path.is_file():
        raise CheckpointError(f"curriculum.start_from={path}: no such checkpoint file or stage folder")
    return path


class Curriculum:
    """Runs the stages in order with one set of networks; see the module docstring."""

    def __init__(self, plain: dict, run_dir: Path, state: dict | None) -> None:
        self.plain, self.run_dir = plain, run_dir
        self.cur = plain["curriculum"]
        perturb = (plain["env"].get("params") or {}).get("perturb")
        if not unperturbed(perturb):  # ``+perturb=...``: every stage trains (and is gated) on the perturbed robot
            for env in self.cur["stages"].values():
                env["params"] = {**dict(env.get("params") or {}), "perturb": perturb}
        for stage in self.cur["order"]:
            if stage not in self.cur["stages"]:
                raise ConfigError(
                    f"curriculum.order names {stage!r}; known stages: {', '.join(self.cur['stages'])}"
                )
            scaled_budget(self.cur, stage)
            training_env_config(self.cur, stage)  # checks the rehearsal settings
        if self.cur["on_budget"] not in ("advance", "stop"):
            raise ConfigError(f"curriculum.on_budget={self.cur['on_budget']!r} is invalid; allowed: advance, stop")
        self.gate = Gate.from_cfg(self.cur["gate"])
        self.state = state or {"config": plain, "stages": {}, "total_frames": 0, "gate_log": []}
        self.gate_log = GateLog(run_dir, self.state["gate_log"])

    def _in_run(self, path: Path) -> str:
        """``path`` as the state file records it: relative to the run folder when inside it, so a run folder that
        moves (to another disk or machine) still resumes."""
        try:
            return Path(path).resolve().relative_to(self.run_dir.resolve()).as_posix()
        except ValueError:
            return str(path)

    def _finished_checkpoint(self, stage: str, recorded: str) -> Path:
        """The checkpoint a finished stage hands over: the recorded path (relative to the run folder, or absolute
        from an older state file), else the file of that name in the stage's own checkpoint folder here."""
        path = Path(recorded)
        path = path if path.is_absolute() else self.run_dir / path
        if not path.is_file():
            moved = self.run_dir / stage / "checkpoints" / path.name
            if not moved.is_file():
                raise CheckpointError(f"resume={self.run_dir}: {stage} finished with checkpoint {recorded}, which is "
                                      f"neither there nor at {moved}")
            path = moved
        return path

    def _save_state(self) -> None:
        self.state["gate_log"] = self.gate_log.rows
        _write_json(self.run_dir / STATE_FILE, self.state)

    def run(self) -> dict:
        seed = int(self.plain["seed"])
        reward_cfg = self.plain.get("reward")
        order = list(self.cur["order"])
        first = make_env(self.cur["stages"][order[0]], reward_cfg, seed, self.plain["obs_norm"])
        parts = build_algorithm(self.plain["algo"], first, learner_device(self.plain))
        self.obs_shape = tuple(first.observation_spec["observation"].shape)
        first.close()
        logger = make_logger(self.plain["logger"], self.run_dir, f"curriculum_{self.plain['algo']['name']}_s{seed}")
        replay, norm_state = None, None
        handed_over = start_checkpoint(self.cur.get("start_from"))
        try:
            for k, stage in enumerate(order):
                done = self.state["stages"].get(stage)
                if done is not None and done.get("finished"):
                    handed_over = self._finished_checkpoint(stage, done["checkpoint"])
                    continue
                if handed_over is not None:
                    # the agent, its statistics (and, with train.save_replay_buffer, its replay) of the last
                    # finished stage live in its checkpoint: a resumed run hands them over like an unbroken one
                    norm_state, replay = self._hand_over(handed_over, parts)
                    handed_over = None
                phase = self._stage_phase(k, stage, parts, logger, replay, norm_state)
                result = phase.run(final_eval=False)
                decision = self._final_decision(stage, phase)
                ckpt = phase.ckpts.list()[-1]
                self.state["total_frames"] += phase.progress.frames
                last = phase.progress.eval_history[-1]
                self.state["stages"][stage] = {
                    "finished": True, "frames": phase.progress.frames, "episodes": phase.progress.episodes,
                    "decision": decision.decision,
                    "reason": decision.reason, "eval": last, "checkpoint": self._in_run(ckpt),
                    "wall_time_s": result["wall_time_s"],
                }
                self._save_state()
                replay = phase.replay if self.cur["carry"]["replay"] else None
                norm = obs_normalizer(phase.train_env)
                norm_state = norm.state_dict() if norm is not None and self.cur["carry"]["obs_norm"] else None
                phase.eval_env.close()
                if decision.decision == "budget" and self.cur["on_budget"] == "stop":
                    log.warning("curriculum stops at %s: %s", stage, decision.reason)
                    break
        finally:
            logger.close()
        return self._summary()

    def _hand_over(self, path: Path, parts: AlgorithmParts) -> tuple[dict | None, object]:
        """Put a finished stage's agent (weights, optimiser states) back into ``parts``, as an unbroken run has it.

        Returns the observation statistics and replay buffer that the next stage carries (None where reset).
        """
        if not path.is_file():
            raise CheckpointError(f"curriculum resume: the finished stage's checkpoint {path} is missing; the next "
                                  "stage would start from untrained weights")
        state = torch.load(path, map_location="cpu", weights_only=False)
        try:
            # the next stage's learner counts its updates from 0, as in an unbroken run
            Learner(parts).load_state_dict(state["learner"])
            for key, module in parts.extra_modules.items():
                module.load_state_dict(state["extra_modules"][key])
        except (RuntimeError, KeyError, ValueError) as exc:
            raise CheckpointError(f"checkpoint {path} does not hold an agent of this curriculum's algo and "
                                  f"network sizes: {exc}") from exc
        log.info("agent handed over from %s (carry: %s)", path, self.cur["carry"])
        norm_state = state.get("obs_norm") if self.cur["carry"]["obs_norm"] else None
        replay = None
        if self.cur["carry"]["replay"] and state.get("replay") is not None:
            replay = make_replay(self.plain["algo"], module_device(parts.loss))
            load_replay(replay, state["replay"])
        elif self.cur["carry"]["replay"]:
            log.warning("curriculum.carry.replay=true, but %s holds no replay buffer (it was written with "
                        "train.save_replay_buffer=false): the stage starts with an empty one", path)
        return norm_state, replay

    def _stage_phase(self, k: int, stage: str, parts: AlgorithmParts, logger: object, replay: object,
                     norm_state: dict | None) -> OffPolicyPhase:
        cfg = stage_config(self.plain, stage)
        seed = int(self.plain["seed"]) + k * STAGE_SEED_STRIDE
        env = make_env(training_env_config(self.cur, stage), cfg.get("reward"), seed, cfg["obs_norm"])
        eval_env = make_env(cfg["env"], cfg.get("reward"), seed + int(cfg["eval"]["seed_offset"]), cfg["obs_norm"],
                            frozen_norm=True)
        shape = tuple(env.observation_spec["observation"].shape)
        if shape != self.obs_shape:
            raise ConfigError(f"curriculum stage {stage!r} has observations of shape {shape}, but the agent was "
                              f"built for {self.obs_shape}; all stages need the same observation layout")
        norm = obs_normalizer(env)
        if norm is not None and norm_state is not None:
            norm.load_state_dict(norm_state)
        if receives_hand_over(self.cur, stage) and not self.cur["carry"]["entropy"]:
            reset_entropy(parts, float(self.plain["algo"].get("alpha_init", 1.0)))
        lo, hi, _ = scaled_budget(self.cur, stage)
        stage_dir = self.run_dir / stage

        def stop(history: list[dict], frames: int) -> bool:
            decision = self.gate.decide(history, frames, lo, hi)
            self.gate_log.add(stage, frames, self.state["total_frames"] + frames, history[-1], decision)
            self._save_state()
            return decision.decision == "advance"

        phase = OffPolicyPhase(cfg, stage_dir, env, eval_env, parts, logger, reward_term_names(env),
                               replay=replay, stop_fn=stop, log_prefix=f"{stage}/")
        found = CheckpointManager(stage_dir).latest_good()
        if found is not None:
            path, state = found
            try:
                phase.load_state_dict(state)
            except (RuntimeError, KeyError, ValueError) as exc:
                raise CheckpointError(f"checkpoint {path} does not match this curriculum: {exc}") from exc
            log.info("resuming %s from %s (%d frames)", stage, path, phase.progress.frames)
        return phase

    def _final_decision(self, stage: str, phase: OffPolicyPhase) -> GateDecision:
        """The gate's verdict when a stage ends: its last decision, or a closing evaluation at the budget."""
        p = phase.progress
        lo, hi, _ = scaled_budget(self.cur, stage)
        if p.stopped_early:
            return self.gate.decide(p.eval_history, p.frames, lo, hi)
        if not p.eval_history or p.eval_history[-1]["frames"] != p.frames:
            phase._log_eval(phase.evaluate(int(phase.cfg["eval"]["episodes"])))
        decision = self.gate.decide(p.eval_history, p.frames, lo, hi)
        self.gate_log.add(stage, p.frames, self.state["total_frames"] + p.frames, p.eval_history[-1], decision)
        return decision

    def _summary(self) -> dict:
        stages = self.state["stages"]
        last_stage = [s for s in self.cur["order"] if s in stages][-1]
        summary = {
            "env": "curriculum",
            "algo": self.plain["algo"]["name"],
            "reward": (self.plain.get("reward") or {}).get("name"),
            "seed": int(self.plain["seed"]),
            "frames": self.state["total_frames"],
            "episodes": sum(int(s["episodes"]) for s in stages.values()),
            "eval": stages[last_stage]["eval"],
            "stages": stages,
            "budget_scale": self.cur["budget_scale"],
            "carry": self.cur["carry"],
            "run_dir": str(self.run_dir),
        }
        return summary


def curriculum_job(cfg: DictConfig) -> dict:
    """``python train.py pipeline=curriculum [curriculum.budget_scale=0.1]`` or ``resume=<run dir>``."""
    state = None
    if cfg.get("resume"):
        run_dir = Path(cfg.resume)
        if not (run_dir / STATE_FILE).is_file():
            raise CheckpointError(f"resume={run_dir}: no {STATE_FILE} (not a curriculum run folder)")
        state = json.loads((run_dir / STATE_FILE).read_text())
        plain = state["config"]
        plain["device"] = cfg.get("device", "cpu")  # where this process learns (a machine's, not the run's)
    else:
        run_dir = hydra_run_dir()
        plain = OmegaConf.to_container(cfg, resolve=True)
    check_config(plain)
    if state is None:
        refuse_occupied_run_dir(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    set_threads(plain["threads"])
    seed_everything(int(plain["seed"]))
    with run_lock(run_dir):
        summary = Curriculum(plain, run_dir, state).run()
    write_summary(run_dir, summary)
    _write_text(run_dir / "curriculum.md", curriculum_markdown(summary, plain["curriculum"].get("thesis")))
    print(curriculum_table(summary), flush=True)
    return summary


def curriculum_markdown(summary: Mapping, thesis: Mapping | None) -> str:
    """Per-stage frames, gate decision and final gate evaluation, with the thesis's Table 14 row beside each."""
    results = (thesis or {}).get("results", {})
    header = ["stage", "frames", "decision", "SR [95% CI]", "CR", "mean length", "return (mean ± std)",
              f"thesis SR / CR / length / return ({(thesis or {}).get('source', '–')})"]
    rows = []
    for stage, row in summary["stages"].items():
        ev, ref = row["eval"], results.get(stage)
        ref_text = "–" if not ref else (f"{fmt(ref['success_rate'], 2)} / {fmt(ref['collision_rate'], 2)} / "
                                       f"{fmt(ref['mean_length'], 1)} / {fmt(ref['mean_return'], 1)} ± "
                                       f"{fmt(ref['std_return'], 1)}")
        rows.append([stage, row["frames"], row["decision"], f"{fmt(ev['success_rate'], 2)} {ci_text(ev['success_ci'])}",
                     fmt(ev["collision_rate"], 2), fmt(ev["mean_length"], 1),
                     f"{fmt(ev['mean_return'], 1)} ± {fmt(ev.get('std_return'), 1)}", ref_text])
    intro = (f"Curriculum, {summary['algo']}, seed {summary['seed']}, {summary['frames']} frames in all; each stage's "
             f"last gate evaluation (n = {next(iter(summary['stages'].values()))['eval']['n']}).")
    return "\n".join([intro, "", *md_table(header, rows)]) + "\n"


def curriculum_table(summary: Mapping) -> str:
    lines = ["", "Curriculum", f"{'stage':<8}{'frames':>10}{'SR':>7}{'95% CI':>16}{'CR':>7}{'decision':>10}"]
    for stage, row in summary["stages"].items():
        ev = row["eval"]
        lo, hi = ev["success_ci"]
        lines.append(f"{stage:<8}{row['frames']:>10}{ev['success_rate']:>7.2f}{f'[{lo:.2f}, {hi:.2f}]':>16}"
                     f"{ev['collision_rate']:>7.2f}{row['decision']:>10}")
    lines.append(f"run folder: {summary['run_dir']}")
    return "\n".join(lines)
