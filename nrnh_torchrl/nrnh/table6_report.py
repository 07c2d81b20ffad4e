"""Table 6, Table 4 and Figs. 11–12 of the NRNH-AR paper from the runs of :mod:`nrnh_torchrl.nrnh.table6`.

Two success measures, both with the true n: the DRL training episodes that found the target (the paper's
accuracy, k / 210), and the deterministic evaluation after training on other seeds' starts. "Episodes to 90 %"
is the first DRL episode at which the success rate over the last ``reach_window`` episodes reaches ``reach_level``.
"""

from __future__ import annotations

import csv
import json
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from nrnh_torchrl.evaluation.metrics import wilson_interval  # noqa: E402

TITLE = "NRNH-AR Table 6 (ours beside the paper's)"
FIG11 = ("DQN", "DDPG", "TD3", "SAC", "NRNH-AR")
FIG12 = ("DDPG-m", "TD3-m", "SAC-m", "NRNH-AR")


def episodes_to_reach(success: Sequence[bool], window: int, level: float) -> int | None:
    """1-based DRL episode at which the rolling success rate over ``window`` episodes first reaches ``level``."""
    for i in range(window, len(success) + 1):
        if sum(success[i - window:i]) / window >= level - 1e-12:
            return i
    return None


def _load(run_dir: Path) -> tuple[dict, dict] | None:
    s, c = run_dir / "summary.json", run_dir / "phase_curves.json"
    if not s.is_file() or not c.is_file():
        return None
    return json.loads(s.read_text()), json.loads(c.read_text())


def _pct(k: int, n: int) -> str:
    lo, hi = wilson_interval(k, n)
    return f"{100 * k / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}] (n={n})" if n else "-"


def _row(method: str, results: list[tuple[dict, dict]], job: Mapping, paper: object) -> dict:
    drl = [c["drl"] for _, c in results]
    k_train = sum(sum(d["episode_success"]) for d in drl)
    n_train = sum(len(d["episode_success"]) for d in drl)
    k_eval = sum(round(s["eval"]["success_rate"] * s["eval"]["n"]) for s, _ in results)
    n_eval = sum(s["eval"]["n"] for s, _ in results)
    reach = [episodes_to_reach(d["episode_success"], int(job["reach_window"]), float(job["reach_level"]))
             for d in drl]
    return {
        "method": method, "paper_pct": paper, "seeds": len(results),
        "train_success": k_train / n_train if n_train else None, "train_k": k_train, "train_n": n_train,
        "train_ci": list(wilson_interval(k_train, n_train)),
        "eval_success": k_eval / n_eval if n_eval else None, "eval_k": k_eval, "eval_n": n_eval,
        "eval_ci": list(wilson_interval(k_eval, n_eval)),
        "eval_per_seed": [s["eval"]["success_rate"] for s, _ in results],
        "episodes_to_reach": reach,
        "mean_eval_return": statistics.fmean(s["eval"]["mean_return"] for s, _ in results),
        "mean_wall_s": statistics.fmean(s["wall_time_s"] for s, _ in results),
    }


def _table4(results: list[tuple[dict, dict]]) -> list[dict]:
    rows = []
    for name in ("ssl", "usl", "drl"):
        phases = [p for s, _ in results for p in s["phase_results"] if p["name"] == name]
        if not phases:
            continue
        conv = [p["converged_at_step"] if p["converged_at_step"] is not None else p["steps"] for p in phases]
        delays = [p["reaction_delay_ms"] for p in phases if p["reaction_delay_ms"] is not None]
        rows.append({"phase": name, "buffer_at_convergence": statistics.fmean(conv),
                     "converged": sum(p["converged_at_step"] is not None for p in phases), "runs": len(phases),
                     "steps": statistics.fmean(p["steps"] for p in phases),
                     "cpu_util": statistics.fmean(p["cpu_util"] for p in phases),
                     "oscillation": statistics.fmean(p["oscillation"] for p in phases),
                     "reaction_delay_ms": statistics.fmean(delays) if delays else None})
    return rows


def _curves(path: Path, title: str, methods: Sequence[str], by_method: Mapping[str, list], smooth: int = 10) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for m in methods:
        runs = by_method.get(m)
        if not runs:
            continue
        returns = [c["drl"]["episode_returns"] for _, c in runs]
        n = min(len(r) for r in returns)
        arr = np.array([r[:n] for r in returns])
        smooth = max(1, min(smooth, n))
        kernel = np.ones(smooth) / smooth
        sm = np.array([np.convolve(r, kernel, mode="valid") for r in arr])
        x = np.arange(smooth, n + 1)
        mean, std = sm.mean(0), sm.std(0)
        ax.plot(x, mean, label=f"{m} ({len(runs)} seeds)")
        ax.fill_between(x, mean - std, mean + std, alpha=0.2)
    ax.set_xlabel("DRL episode")
    ax.set_ylabel(f"episode reward (moving mean of {smooth})")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _table6_lines(rows: Sequence[Mapping], job: Mapping) -> list[str]:
    """Table 6's columns, one line per method (its seeds pooled)."""
    lines = ["| method | paper accuracy | DRL episodes successful (paper's measure) | final eval success | "
             f"episodes to {int(100 * job['reach_level'])} % (per seed) | mean eval return | wall s / run |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        name = r["method"] + (f" ({r['group']})" if "group" in r else "")
        reach = ", ".join("-" if e is None else str(e) for e in r["episodes_to_reach"])
        paper_s = "-" if r["paper_pct"] is None else f"{r['paper_pct']:.2f} %"
        lines.append(f"| {name} | {paper_s} | {_pct(r['train_k'], r['train_n'])} | {_pct(r['eval_k'], r['eval_n'])} "
                     f"| {reach} | {r['mean_eval_return']:.2f} | {r['mean_wall_s']:.0f} |")
    return lines


def write_report(out: Path, job: Mapping, runs: list[tuple], commands: Mapping, wall: float,
                 cnn2_dir: Path | None) -> dict:
    """Write table6.{md,csv,json}, fig11.png and fig12.png into ``out``; returns their paths and the rows."""
    by_group: dict[str, dict[str, list]] = {}
    for method, _env, seed, group in runs:
        loaded = _load((out / "runs" / f"{group}_{method}_s{seed}").resolve())
        if loaded is not None:
            by_group.setdefault(group, {}).setdefault(method, []).append(loaded)
    table = by_group.get("table6", {})
    paper = job["paper"]
    rows = [_row(m, table[m], job, paper.get(m)) for m in job["methods"] if m in table]
    extra = [{"group": g, **_row(spec["method"], by_group[g][spec["method"]], job, paper.get(g))}
             for g, spec in (job["extra_envs"] or {}).items() if spec["method"] in by_group.get(g, {})]
    arenas = {name: {"env": spec["env"],
                     "rows": [_row(m, by_group[f"arena_{name}"][m], job, None) for m in spec["methods"]
                              if m in by_group.get(f"arena_{name}", {})]}
              for name, spec in (job.get("arenas") or {}).items()}
    t4 = _table4(table.get("NRNH-AR", []))
    loaded_runs = [r for methods in by_group.values() for results in methods.values() for r in results]
    run_wall = sum(s["wall_time_s"] for s, _ in loaded_runs)
    lines = [f"# {job.get('title') or TITLE}", "",
             f"{len(job['seeds'])} seeds, {job['drl_episodes']} DRL episodes of at most 30 steps each; "
             f"CNN2 in the loop: {cnn2_dir if cnn2_dir else 'no (ground-truth collision case)'}; "
             f"this invocation {wall:.0f} s (runs with a summary.json from before are not re-run); the "
             f"{len(loaded_runs)} runs' own wall times sum to {run_wall:.0f} s, {job['workers']} at a time.", "",
             *_table6_lines(rows + extra, job)]
    for name, arena in arenas.items():
        if arena["rows"]:
            lines += ["", f"## Arena ({name}): `{arena['env']}`", "", *_table6_lines(arena["rows"], job)]
    t4_by_method = {m: _table4(table[m]) for m in job.get("table4_methods") or ["NRNH-AR"] if table.get(m)}
    for method, t4_rows in t4_by_method.items():
        lines += ["", f"## Table 4 ({method}, mean over seeds)", "",
                  "| phase | experience buffer at convergence | converged runs | steps | CPU (cores busy) | "
                  "learning oscillation sigma(A) | reaction delay ms |", "|---|---|---|---|---|---|---|"]
        for r in t4_rows:
            d = "-" if r["reaction_delay_ms"] is None else f"{r['reaction_delay_ms']:.2f}"
            lines.append(f"| {r['phase']} | {r['buffer_at_convergence']:.0f} | {r['converged']}/{r['runs']} | "
                         f"{r['steps']:.0f} | {r['cpu_util']:.2f} | {r['oscillation']:.4f} | {d} |")
    if t4_by_method:
        lines.append("")
        lines.append("Paper Table 4: SSL 50 / 10 % / 0.4127 / 0.1 s; USL 640 / 60 % / 0.0939 / 0.1 s; "
                     "DRL 850 / 90 % / 0.0034 / 0.1 s (buffer / GPU share / sigma(A) / reaction delay, Jetson Nano).")
    lines += ["", "## Commands", ""] + [f"- `{c}`" for c in commands.values()]
    md = out / "table6.md"
    md.write_text("\n".join(lines) + "\n")
    with open(out / "table6.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "group", "paper_pct", "train_k", "train_n", "train_success", "eval_k", "eval_n",
                    "eval_success", "episodes_to_reach"])
        arena_rows = [{**r, "group": f"arena_{name}"} for name, a in arenas.items() for r in a["rows"]]
        for r in rows + extra + arena_rows:
            w.writerow([r["method"], r.get("group", "table6"), r["paper_pct"], r["train_k"], r["train_n"],
                        r["train_success"], r["eval_k"], r["eval_n"], r["eval_success"],
                        " ".join(str(e) for e in r["episodes_to_reach"])])
    (out / "table6.json").write_text(json.dumps({"rows": rows, "extra": extra, "arenas": arenas, "table4": t4,
                                                 "table4_by_method": t4_by_method, "wall_time_s": wall,
                                                 "runs_wall_time_s": run_wall,
                                                 "commands": list(commands.values())}, indent=1))
    _curves(out / "fig11.png", "DRL episode reward: baselines vs NRNH-AR (Fig. 11)", FIG11, table)
    _curves(out / "fig12.png", "DRL episode reward: '-m' variants vs NRNH-AR (Fig. 12)", FIG12, table)
    if job.get("figure"):  # one more figure over every method run (e.g. the phase orders)
        _curves(out / job["figure"]["file"], job["figure"]["title"], list(table), table)
    return {"table_md": str(md), "rows": rows, "extra": extra, "arenas": arenas, "table4": t4, "wall_time_s": wall}
