"""Packing a finished run into the zoo, and evaluating a zoo agent by its kind.

Packing keeps what acting needs (weights, observation statistics, the composed config) and, where a suite
fine-tunes the agent (``--keep-optimizers``), the optimiser moments; it drops replay, RNG streams and other resume
state, and writes tensors and plain containers only. A zoo entry records its measured success: ``episodes``
deterministic episodes from a seed disjoint from training and in-training evaluation, with a 95 % Wilson
interval and the per-episode outcomes, which :func:`check_entry` replays as a regression test.
"""

from __future__ import annotations

import json
import subprocess
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import torch

from nrnh_torchrl.core.checkpoint import CheckpointManager, atomic_save, load_checkpoint
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.zoo.manifest import FORMAT, KINDS, MANIFEST, ZOO_DIR, ZooEntry, load_manifest, sha256_of

# evaluation episodes of a zoo entry start here (training seeds are small, in-training evaluation adds 1 000 003)
ZOO_EVAL_SEED = 7_000_001


def plain_tensors(obj: object) -> object:
    """``obj`` with numpy arrays as tensors and numpy scalars as Python numbers (``weights_only``-loadable)."""
    if isinstance(obj, np.ndarray):
        return torch.from_numpy(obj.copy())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, Mapping):
        return {k: plain_tensors(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return type(obj)(plain_tensors(v) for v in obj)
    return obj


def half_precision(state: Mapping) -> dict:
    """A CNN record (``models.cnn`` format) with its floating weights stored as float16; loading casts back."""
    out = dict(state)
    out["state_dict"] = {k: v.half() if v.is_floating_point() else v for k, v in state["state_dict"].items()}
    out["stored_precision"] = "float16"
    return out


def held_out_accuracy(weights: Path, test_set: Path) -> float:
    """Accuracy of a saved CNN1 / CNN2 on a perception job's held-out database (``datasets/<net>_test.npz``)."""
    from nrnh_torchrl.models.cnn import load_model
    from nrnh_torchrl.nrnh.perception.training import evaluate
    from nrnh_torchrl.nrnh.vision import concat_views, single_views

    model, record = load_model(weights)
    size = tuple(record["input_size"])
    if record["input"] == "o_co":
        key, preprocess = "views", lambda x: concat_views(x, size)
    else:
        key, preprocess = "image", lambda x: single_views(x, size)
    data = np.load(test_set)
    return evaluate(model, torch.from_numpy(data[key]), torch.from_numpy(data["label"]), preprocess,
                    len(record["classes"]))["accuracy"]


def _source_checkpoint(run: Path) -> tuple[Path, dict]:
    if run.is_file():
        return run, load_checkpoint(run)
    found = CheckpointManager(run).latest_good()
    if found is None:
        raise CheckpointError(f"{run}: no loadable checkpoint to pack")
    return found


def _drl_phase(run: Path) -> tuple[Path, dict]:
    phases = sorted((run / "phases").glob("*_drl.pt")) if run.is_dir() else [run]
    if not phases:
        raise CheckpointError(f"{run}: no phases/<n>_drl.pt to pack (not a finished tri-fold run)")
    return phases[-1], load_checkpoint(phases[-1])


def agent_state(kind: str, state: Mapping, keep_optimizers: bool) -> dict:
    """The part of a run's checkpoint a zoo agent keeps."""
    if kind == "offpolicy":
        learner = dict(state["learner"])
        if not keep_optimizers:
            learner.pop("optimizers", None)
        keep = {"learner": learner, "obs_norm": state.get("obs_norm"), "extra_modules": state.get("extra_modules", {}),
                "progress": {"frames": int(state["progress"]["frames"]),
                             "episodes": int(state["progress"]["episodes"])}}
    elif kind == "trifold":
        keep = {"nets": state["nets"], "phase": state["phase"],
                "result": {k: v for k, v in state["result"].items()
                           if k not in ("level_history", "episode_returns", "episode_success")}}
    else:
        keep = {"q_table": state["q_table"], "progress": {k: state["progress"][k] for k in ("frames", "episodes")}}
    return plain_tensors({"format": 1, "config": state["config"], **keep})


def evaluate_agent(kind: str, state: Mapping, path: Path, episodes: int, seed: int, cnn2: Path | None = None,
                   env_cfg: Mapping | None = None) -> dict:
    """``episodes`` deterministic episodes from ``seed``: {n, successes, success_rate, success_ci, outcomes, ...}."""
    if kind == "offpolicy":
        from nrnh_torchrl.evaluation.config_eval import evaluate_policy
        from nrnh_torchrl.evaluation.failures import FailureRules
        from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, restore_agent

        agent = restore_agent(LoadedCheckpoint(path, dict(state)), env_cfg or state["config"]["env"], seed)
        try:
            stats, _ = evaluate_policy(agent.env, agent.policy, episodes, seed, FailureRules(), agent.term_names)
        finally:
            agent.env.close()
        stats["outcomes"] = [row["outcome"] for row in stats.pop("episodes")]
    elif kind == "trifold":
        from nrnh_torchrl.nrnh.trifold import evaluate_saved_agent

        stats = evaluate_saved_agent(state, cnn2, episodes, seed)
    else:
        from nrnh_torchrl.core.tabular import evaluate_saved

        stats = evaluate_saved(state, episodes, seed)
    keep = ("n", "success_rate", "success_ci", "collision_rate", "timeout_rate", "mean_return", "mean_length")
    out = {k: stats[k] for k in keep if k in stats}
    out["successes"] = sum(o == "success" for o in stats["outcomes"])
    out["outcomes"] = "".join({"success": "S", "collision": "C"}.get(o, "T") for o in stats["outcomes"])
    return out


def observation_of(kind: str, state: Mapping) -> str:
    """What the agent reads, in words: the observation shape of its env (for a manifest, and for refusals)."""
    if kind == "trifold":
        first = next(v for k, v in state["nets"]["actor"].items() if k.endswith("weight"))
        return f"({first.shape[1]},) [ultrasonic distance, collision case, previous action]"
    if kind == "tabular":
        return "a Discrete lattice cell index"
    from nrnh_torchrl.evaluation.policy_io import observation_layout

    shape, features = observation_layout(state["config"]["env"], state["config"].get("reward"))
    return f"{shape}" + (f" {list(features)}" if features else "")


def _git_commit() -> str | None:
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).resolve().parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def training_command(run: Path) -> str | None:
    """``python train.py <overrides>`` from a Hydra run folder's ``.hydra/overrides.yaml`` (run-folder and
    progress-bar overrides left out: they do not change what is trained)."""
    import yaml

    run_dir = run if run.is_dir() else run.parent.parent
    path = run_dir / ".hydra" / "overrides.yaml"
    if not path.is_file():
        return None
    kept = [o for o in yaml.safe_load(path.read_text()) or []
            if not o.startswith(("hydra.", "train.progress_bar="))]
    return " ".join(["python train.py", *kept])


def _write_file(root: Path, name: str, role: str, obj: Mapping) -> dict:
    rel = f"{name}/{role}.pt"
    atomic_save(obj, root / rel, digest=False)  # the manifest holds the zoo's hashes
    return {"path": rel, "sha256": sha256_of(root / rel), "bytes": (root / rel).stat().st_size}


def _run_frames(run: Path, saved: Mapping, state: Mapping) -> int:
    """Frames of the training that made the agent: the run folder's ``summary.json`` (all phases of a tri-fold run;
    a curriculum stage folder's own stage), else the checkpoint's progress."""
    summary = run / "summary.json" if run.is_dir() else None
    if summary is not None and summary.is_file():
        return int(json.loads(summary.read_text())["frames"])
    return int(saved.get("progress", {}).get("frames", state.get("result", {}).get("steps", 0)))


def add_entry(name: str, run: Path, kind: str, record: Mapping, episodes: int, keep_optimizers: bool = False,
              cnn_dir: Path | None = None, env_cfg: Mapping | None = None, root: Path = ZOO_DIR,
              trained_at: str | None = None) -> dict:
    """Pack ``run`` as zoo agent ``name``, evaluate it and write its manifest entry (replacing one of that name).

    ``record`` carries the fields a person supplies: work, description, the exact training command.
    """
    if kind not in KINDS:
        raise ConfigError(f"kind={kind!r} is invalid; allowed: {', '.join(KINDS)}")
    root = Path(root)
    src, state = _drl_phase(run) if kind == "trifold" else _source_checkpoint(run)
    files = {"agent": _write_file(root, name, "agent", agent_state(kind, state, keep_optimizers))}
    cnn2 = None
    notes: dict = {}
    if kind == "trifold":
        if cnn_dir is None:
            raise ConfigError("a tri-fold agent needs --cnn-dir, the perception folder holding its cnn1.pt / cnn2.pt")
        for role in ("cnn1", "cnn2"):
            full = torch.load(cnn_dir / f"{role}.pt", map_location="cpu", weights_only=True)
            files[role] = _write_file(root, name, role, half_precision(full))
            test_set = cnn_dir / "datasets" / f"{role}_test.npz"
            if test_set.is_file():  # the precision is kept only where the held-out accuracy holds: both recorded
                notes[f"{role}_held_out"] = {
                    "n": int(len(np.load(test_set)["label"])),
                    "accuracy_float32": held_out_accuracy(cnn_dir / f"{role}.pt", test_set),
                    "accuracy_float16": held_out_accuracy(root / files[role]["path"], test_set)}
        cnn2 = root / files["cnn2"]["path"]
    agent_path = root / files["agent"]["path"]
    saved = torch.load(agent_path, map_location="cpu", weights_only=True)
    seed = ZOO_EVAL_SEED + int(saved["config"]["seed"])
    ev = evaluate_agent(kind, saved, agent_path, episodes, seed, cnn2, env_cfg)
    entry = {
        **record, "kind": kind, "seed": int(saved["config"]["seed"]),
        "frames": _run_frames(run, saved, state),
        "env": (env_cfg or saved["config"]["env"])["name"], "observation": observation_of(kind, saved),
        "trained_at_commit": trained_at or _git_commit(),
        "packed_from": src.name, "files": files, "fine_tunable": kind == "offpolicy" and keep_optimizers,
        "evaluation": {"seed": seed, **ev,
                       "command": f"python -m nrnh_torchrl.zoo evaluate {name} --episodes {episodes}"},
        **({"notes": notes} if notes else {}),
    }
    if not entry.get("command"):
        entry["command"] = training_command(run)
    manifest = load_manifest(root)
    manifest["format"] = FORMAT
    manifest["agents"][name] = entry
    manifest["agents"] = dict(sorted(manifest["agents"].items()))
    tmp = root / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=1) + "\n")
    tmp.replace(root / MANIFEST)
    return entry


def load_entry(entry: ZooEntry) -> tuple[dict, Path, Path | None]:
    """(agent state, agent file, CNN2 file or None) of a verified entry; CheckpointError naming the entry."""
    path = entry.path("agent")
    try:
        state = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:
        raise CheckpointError(f"zoo entry {entry.name!r}: {path.name} does not load ({type(exc).__name__}: "
                              f"{str(exc).splitlines()[0]})") from exc
    if int(state.get("config", {}).get("seed", -1)) != int(entry.record["seed"]):
        raise CheckpointError(f"zoo entry {entry.name!r}: {path.name} was trained with seed "
                              f"{state.get('config', {}).get('seed')}, the manifest says {entry.record['seed']}")
    cnn2 = entry.path("cnn2") if entry.kind == "trifold" else None
    if entry.kind == "trifold":
        entry.path("cnn1")
    return state, path, cnn2


def check_entry(entry: ZooEntry, episodes: int) -> dict:
    """Load a verified entry and replay the first ``episodes`` of its recorded evaluation.

    It passes when the recorded success rate lies inside the 95 % Wilson interval of the short run (the
    regression band: with 10 episodes and a recorded 0.95, 8 or fewer successes fail) — it fails when a change to
    an env, a transform or a network breaks the shipped agent. The matching outcomes are reported beside it.
    """
    state, path, cnn2 = load_entry(entry)
    ev = entry.record["evaluation"]
    n = min(int(episodes), int(ev["n"]))
    env_cfg = entry.record.get("eval_env")
    got = evaluate_agent(entry.kind, state, path, n, int(ev["seed"]), cnn2, env_cfg)
    lo, hi = wilson_interval(got["successes"], n)
    recorded = float(ev["success_rate"])
    same = sum(a == b for a, b in zip(got["outcomes"], ev["outcomes"][:n], strict=True))
    return {"name": entry.name, "n": n, "successes": got["successes"], "band": [lo, hi], "recorded": recorded,
            "same_outcomes": same, "ok": lo - 1e-12 <= recorded <= hi + 1e-12}
