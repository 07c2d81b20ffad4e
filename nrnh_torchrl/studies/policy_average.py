"""Average the actor weights of a run's last checkpoints into one checkpoint: a post-hoc weight average (SWA).

    python -m nrnh_torchrl.studies.policy_average <run dir> [--last-frames 25000] [--out DIR]
    python -m nrnh_torchrl.studies.policy_average <ckpt> <ckpt> ... --out <dir>

In neither the thesis nor the published code. At a constant learning rate the stage-1 policy keeps moving:
consecutive checkpoints fail different episodes (README "SAC on curriculum stage 1"), so the uniform mean of
their actor weights (Izmailov et al.'s stochastic weight averaging, applied to the policy only) may fail fewer.
Only the actor is averaged (the eval policy is the actor); every other entry - critics, temperature,
optimisers, counters and the observation statistics the averaged actor is evaluated with - is the newest
checkpoint's. The actors were trained under slowly drifting statistics (``obs_norm.decay``); the newest
ones are the closest to all of them. The output is an ordinary checkpoint, ``<out>/checkpoints/ckpt_<frames>.pt``
(atomic), with a ``policy_average`` entry naming its sources, so ``evaluate.py checkpoint=<out>`` and the
export tools take it as they are. Beside it goes a ``summary.json`` whose one evaluation is the averaged actor's
on the run's own in-training episode set (``seed + eval.seed_offset``, ``eval.episodes``), so the output folder
is a finished run to ``nrnh_torchrl.studies.retest`` and ``retest_paired`` (fresh episodes, paired against
the run it came from). Keep it outside the source run (the default, ``<run>/eval/averaged_last<N>``, is skipped
when the run's parent folder is re-tested), or two runs of one seed meet in one report.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

import torch

from nrnh_torchrl.core.checkpoint import CheckpointManager, load_checkpoint
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.evaluation.direct import evaluate_direct
from nrnh_torchrl.evaluation.metrics import summarize
from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, resolve_checkpoint, restore_agent

ACTOR_PREFIX = "actor_network_params."
# entries of the training config that must agree for weights to be averaged: the same networks on the same inputs
# and the same seed: independently trained networks do not average (their hidden units are not aligned)
SAME = ("algo", "env", "obs_norm", "seed")


def _frames(path: Path) -> int:
    return int(path.stem.split("_")[1])


def last_checkpoints(run_dir: Path, last_frames: int) -> list[Path]:
    """The run's kept checkpoints from ``newest - last_frames`` frames to the newest, oldest first."""
    if last_frames < 0:
        raise ConfigError(f"--last-frames {last_frames}: must be >= 0 (0 = the newest checkpoint alone)")
    kept = CheckpointManager(run_dir).list()
    if not kept:
        raise CheckpointError(f"{run_dir}: no checkpoints in {run_dir / 'checkpoints'}")
    newest = _frames(kept[-1])
    return [p for p in kept if _frames(p) >= newest - last_frames]


def average_states(states: Sequence[dict], names: Sequence[str]) -> dict:
    """The newest (last) state with its actor parameters replaced by the uniform mean over ``states``."""
    if not states:
        raise ConfigError("no checkpoints to average")
    newest = states[-1]
    for name, state in zip(names, states, strict=True):
        for key in SAME:
            if state["config"].get(key) != newest["config"].get(key):
                raise CheckpointError(f"checkpoint {name} has a different {key} config from {names[-1]}: "
                                      f"{state['config'].get(key)} against {newest['config'].get(key)}; "
                                      "only checkpoints of the same networks on the same observations average")
    loss = newest["learner"]["loss"]
    keys = [k for k, v in loss.items() if k.startswith(ACTOR_PREFIX) and torch.is_floating_point(v)]
    if not keys:
        raise ConfigError(f"checkpoint {names[-1]} (algo {newest['config']['algo'].get('name')!r}) has no "
                          f"{ACTOR_PREFIX}* weights; policy averaging needs an actor-critic algorithm: sac, td3, ddpg")
    averaged = dict(loss)
    for key in keys:
        averaged[key] = torch.stack([s["learner"]["loss"][key] for s in states]).mean(0)
    out = dict(newest)
    out["learner"] = dict(newest["learner"], loss=averaged)
    out["policy_average"] = {"checkpoints": list(names), "frames": [int(s["progress"]["frames"]) for s in states],
                             "averaged": "actor weights, uniform; everything else from the newest"}
    return out


def average_checkpoints(paths: Sequence[Path], out_dir: Path) -> Path:
    """Write the average of ``paths`` to ``out_dir/checkpoints``; returns the file written. The newest of them (by
    training frames) gives everything but the actor."""
    loaded = sorted(((load_checkpoint(Path(p)), str(p)) for p in paths),
                    key=lambda pair: int(pair[0]["progress"]["frames"]))
    state = average_states([s for s, _ in loaded], [name for _, name in loaded])
    state.pop("format", None)  # CheckpointManager.save stamps it
    return CheckpointManager(out_dir, keep=10**6).save(state, int(state["progress"]["frames"]))


def in_training_evaluation(ckpt: LoadedCheckpoint) -> dict:
    """The checkpoint's policy on its run's in-training evaluation episodes, as the training loop evaluates it."""
    cfg = ckpt.config
    seed = int(cfg["seed"]) + int(cfg["eval"]["seed_offset"])
    agent = restore_agent(ckpt, cfg["env"], seed)
    try:
        return summarize(evaluate_direct(agent.env, agent.policy, int(cfg["eval"]["episodes"]), seed=seed,
                                         term_names=agent.term_names))
    finally:
        agent.env.close()


def write_summary(checkpoint: Path, out_dir: Path) -> Path:
    """``out_dir/summary.json`` for the averaged checkpoint: the run's identity and the averaged actor's evaluation."""
    ckpt = resolve_checkpoint(checkpoint)
    cfg, frames, state = ckpt.config, ckpt.frames, ckpt.state
    result = in_training_evaluation(ckpt)
    summary = {"env": cfg["env"].get("name"), "algo": cfg["algo"].get("name"), "reward": (cfg.get("reward") or {})
               .get("name"), "seed": int(cfg["seed"]), "frames": frames, "eval": result,
               "eval_history": [{"frames": frames, **result}], "checkpoints": [str(checkpoint)],
               "policy_average": state["policy_average"]}
    path = Path(out_dir) / "summary.json"
    path.write_text(json.dumps(summary, indent=2))
    return path


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sources", nargs="+", type=Path, help="one run folder, or checkpoint files of one run")
    ap.add_argument("--last-frames", type=int, default=25_000,
                    help="with a run folder: average the checkpoints of its last N frames (default 25000)")
    ap.add_argument("--out", type=Path, default=None,
                    help="output folder (default with a run folder: <run>/eval/averaged_last<N>)")
    args = ap.parse_args(argv)
    try:
        if len(args.sources) == 1 and args.sources[0].is_dir():
            run_dir = args.sources[0]
            paths = last_checkpoints(run_dir, args.last_frames)
            out = args.out or run_dir / "eval" / f"averaged_last{args.last_frames}"
        else:
            missing = [str(p) for p in args.sources if not p.is_file()]
            if missing:
                raise CheckpointError(f"not checkpoint files: {', '.join(missing)}; give one run folder or files")
            paths, out = args.sources, args.out
            if out is None:
                raise ConfigError("--out is required when averaging checkpoint files")
        written = average_checkpoints(paths, out)
        summary = write_summary(written, out)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    result = json.loads(summary.read_text())["eval"]
    print(f"averaged {len(paths)} checkpoints ({', '.join(p.name for p in paths)}) -> {written}\n"
          f"in-training evaluation episodes: SR {result['success_rate']:.3f} (n = {result['n']}) -> {summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
