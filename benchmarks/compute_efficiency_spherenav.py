"""Compute-efficiency study on SphereNav: success versus network width and training frames.

Reads finished training runs (any widths and seeds, e.g. of ``+experiment=stage1_sac``) and tabulates, per hidden
width (actor and critics [w, w]): the final deterministic evaluation success pooled over seeds (Wilson 95 %), the
success of every periodic evaluation (mean over seeds: success versus frames), the first evaluation at or above
0.90, actor parameters and FLOPs per decision, and our SAC learner's updates/s at that width (batch and losses
of the runs' config, one thread, medians of alternating repeats measured in this process). Writes
``efficiency.md`` / ``.json`` / ``.png`` under ``--out``.

    python train.py -m +experiment=stage1_sac 'algo.hidden_sizes=[32,32],[64,64],[128,128],[256,256]' seed=1
    python benchmarks/compute_efficiency_spherenav.py --runs <run dir> [<run dir> ...] --out results/eff_spherenav

``--stage stage2`` reads curriculum runs instead (e.g. stage-2 forks of those stage-1 agents, one per width).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
from pathlib import Path

import torch
import yaml
from compute_efficiency import save_figure, two_panels, width_panel
from scaling import interleaved, random_replay, sac_update_case

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.envs import make_env
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.models.flops import count_flops

TARGET = 0.90


def read_run(run_dir: Path, stage: str | None = None) -> dict:
    """Width, seed, algo config, env config and evaluation history of one finished run.

    With ``stage``, ``run_dir`` is a curriculum run and that stage's gate evaluations are its history.
    """
    cfg = yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text())
    summary = json.loads((run_dir / "summary.json").read_text())
    widths = set(cfg["algo"]["hidden_sizes"])
    if len(widths) != 1:
        raise SystemExit(f"{run_dir}: hidden_sizes={cfg['algo']['hidden_sizes']} is not [w, w, ...]")
    run = {"dir": str(run_dir), "width": widths.pop(), "seed": summary["seed"], "algo": cfg["algo"]}
    if stage is None:
        return {**run, "env": cfg["env"], "eval": summary["eval"], "history": summary["eval_history"],
                "wall_s": summary.get("wall_time_s")}
    done = summary.get("stages", {}).get(stage)
    if done is None:
        raise SystemExit(f"{run_dir}: --stage {stage} did not run there; its stages: "
                         f"{', '.join(summary.get('stages', {})) or 'none (not a curriculum run)'}")
    gates = json.loads((run_dir / "gate_log.json").read_text())
    history = [{"frames": g["stage_frames"], "success_rate": g["success_rate"]} for g in gates if g["stage"] == stage]
    return {**run, "env": cfg["curriculum"]["stages"][stage], "eval": done["eval"], "history": history,
            "wall_s": done.get("wall_time_s")}


def decision_cost(algo_cfg: dict, env_cfg: dict) -> dict:
    """Parameters and Linear-layer FLOPs of one deterministic action of the actor at this width."""
    env = make_env(env_cfg, None, 0, None)
    try:
        parts = build_algorithm(algo_cfg, env)
        td = env.reset()
        flops = count_flops(parts.eval_policy, lambda: parts.eval_policy(td.clone()))
        params = sum(p.numel() for p in parts.eval_policy.parameters())
    finally:
        env.close()
    return {"actor_flops": flops, "actor_params": params}


def width_row(width: int, runs: list[dict]) -> dict:
    """Pooled final success, mean success per evaluation frame and the first frame at the target."""
    wins = sum(round(r["eval"]["success_rate"] * r["eval"]["n"]) for r in runs)
    n = sum(r["eval"]["n"] for r in runs)
    frames = sorted(set.intersection(*({h["frames"] for h in r["history"]} for r in runs)))
    curve = [statistics.fmean(next(h["success_rate"] for h in r["history"] if h["frames"] == f) for r in runs)
             for f in frames]
    reach = next((f for f, v in zip(frames, curve, strict=True) if v >= TARGET), None)
    lo, hi = wilson_interval(wins, n)
    return {"width": width, "seeds": sorted(r["seed"] for r in runs), "success_rate": wins / n,
            "success_ci": [lo, hi], "n": n, "frames": frames, "curve": curve, "frames_to_target": reach,
            "wall_s": [r["wall_s"] for r in runs], **decision_cost(runs[0]["algo"], runs[0]["env"])}


def plot(rows: list[dict], path: Path, title: str) -> None:
    fig, left, right = two_panels()
    width_panel(left, rows, "final success (95 % Wilson)", title)
    for r in rows:
        right.plot([f / 1000 for f in r["frames"]], r["curve"], marker=".", label=f"w = {r['width']}")
    right.axhline(TARGET, color="grey", lw=0.8, ls="--")
    right.set(xlabel="training frames (k)", ylabel="evaluation success (mean over seeds)", ylim=(0, 1.05))
    right.legend()
    save_figure(fig, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=Path, nargs="+", required=True, help="finished training run folders")
    parser.add_argument("--updates", type=int, default=100, help="updates per timing")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--stage", help="the runs are curriculum runs: report this stage (e.g. stage2)")
    parser.add_argument("--out", type=Path, default=Path("results/efficiency_spherenav"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores", flush=True)
    runs = [read_run(p, args.stage) for p in args.runs]
    by_width: dict[int, list[dict]] = {}
    for r in runs:
        by_width.setdefault(r["width"], []).append(r)
    rows = [width_row(w, by_width[w]) for w in sorted(by_width)]

    torch.set_num_threads(1)
    env = make_env(runs[0]["env"], None, 0, None)
    data = random_replay(env, 20_000)
    algo = runs[0]["algo"]
    cases = {r["width"]: sac_update_case(env, data, r["width"], algo["batch_size"], args.updates,
                                         bool(algo.get("fast_losses"))) for r in rows}
    env.close()
    ms = interleaved(cases, args.repeats)
    for r in rows:
        r["updates_per_s"] = 1e3 / ms[r["width"]]

    evals = rows[0]["frames"]
    header = ["width", "actor params", "actor FLOPs / decision", "seeds", "final success (n, 95 % Wilson)",
              *(f"SR at {f // 1000}k" for f in evals), f"first eval ≥ {TARGET:.2f}", "SAC updates/s (1 thread)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lo, hi = r["success_ci"]
        at = dict(zip(r["frames"], r["curve"], strict=True))
        reach = f"{r['frames_to_target'] // 1000}k" if r["frames_to_target"] else "not reached"
        lines.append(f"| {r['width']} | {r['actor_params']:,} | {r['actor_flops']:,} | "
                     f"{','.join(map(str, r['seeds']))} | {r['success_rate']:.2f} ({r['n']}, [{lo:.2f}, {hi:.2f}]) | "
                     + " | ".join(f"{at[f]:.2f}" if f in at else "–" for f in evals)
                     + f" | {reach} | {r['updates_per_s']:.0f} |")
    (args.out / "efficiency.md").write_text("\n".join(lines) + "\n")
    (args.out / "efficiency.json").write_text(json.dumps(rows, indent=1) + "\n")
    plot(rows, args.out / "efficiency.png", runs[0]["env"]["name"])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
