"""Aggregate a Hydra multirun over seeds: ``python -m nrnh_torchrl.evaluation.aggregate <multirun dir>``.

Every run folder below the directory with a ``.hydra/overrides.yaml`` is one run; runs are grouped by their
overrides with ``seed`` removed (one group per setting of a sweep such as ``reward.terms.<term>.weight=...
seed=1,2,3``). Per setting: mean and IQM of the final success rate over seeds, each with a percentile
bootstrap 95 % interval over seeds, beside every seed's own success rate with its 95 % Wilson interval.
Writes ``aggregate.md`` (with every run's learning curve: the success rate of its in-training evaluations),
``aggregate.csv`` (a row per setting) and ``aggregate_seeds.csv`` (a row per run).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import yaml

from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.evaluation.report import ci_text, fmt, md_table
from nrnh_torchrl.evaluation.stats import bootstrap_ci, iqm, mean_or_none

SEED_KEYS = ("seed",)


@dataclass(frozen=True)
class RunRecord:
    """One finished run: its folder, its setting (overrides without the seed), seed and final evaluation."""

    path: Path
    setting: str
    seed: int
    eval: dict
    frames: int
    # the setting's overrides one by one (seed removed), for telling what varies across the sweep
    overrides: tuple[str, ...] = ()
    # (frames, success rate) of each in-training evaluation, and the run's wall time (None where not recorded)
    history: tuple[tuple[int, float], ...] = ()
    wall_time_s: float | None = None


def _without_seed(overrides: Sequence[str]) -> list[str]:
    return [o for o in overrides if o.split("=", 1)[0].lstrip("+~") not in SEED_KEYS]


def setting_of(overrides: Sequence[str]) -> str:
    """The overrides that define a setting: all but ``seed=`` (also ``+seed=`` / ``++seed=``), in given order."""
    kept = _without_seed(overrides)
    return ", ".join(kept) if kept else "(no overrides)"


def common_overrides(runs: Sequence[RunRecord]) -> list[str]:
    """Overrides every run of the sweep shares (in the first run's order): the sweep's fixed part."""
    if not runs:
        return []
    shared = set(runs[0].overrides).intersection(*(set(r.overrides) for r in runs[1:]))
    return [o for o in runs[0].overrides if o in shared]


def varied_label(run: RunRecord, common: Sequence[str]) -> str:
    """What sets this run's setting apart from the others of the sweep (its overrides less the common ones)."""
    kept = [o for o in run.overrides if o not in common]
    return ", ".join(kept) if kept else "(common overrides only)"


def find_runs(root: Path) -> tuple[list[RunRecord], list[Path]]:
    """Finished runs below ``root`` and the run folders that have no ``summary.json`` (yet)."""
    runs, incomplete = [], []
    for ov in sorted(Path(root).rglob(".hydra/overrides.yaml")):
        run_dir = ov.parent.parent
        summary_path = run_dir / "summary.json"
        if not summary_path.is_file():
            incomplete.append(run_dir)
            continue
        summary = json.loads(summary_path.read_text())
        if not summary.get("eval"):
            incomplete.append(run_dir)
            continue
        overrides = yaml.safe_load(ov.read_text()) or []
        history = tuple((int(h["frames"]), float(h["success_rate"])) for h in summary.get("eval_history") or [])
        runs.append(RunRecord(run_dir, setting_of(overrides), int(summary["seed"]), summary["eval"],
                              int(summary.get("frames", 0)), tuple(_without_seed(overrides)), history,
                              summary.get("wall_time_s")))
    return runs, incomplete


def group_runs(runs: Sequence[RunRecord]) -> dict[str, list[RunRecord]]:
    """Runs by setting, settings in order of first appearance, runs by seed."""
    groups: dict[str, list[RunRecord]] = {}
    for run in runs:
        groups.setdefault(run.setting, []).append(run)
    return {k: sorted(v, key=lambda r: r.seed) for k, v in groups.items()}


def seed_row(run: RunRecord) -> dict:
    ev = run.eval
    n = int(ev["n"])
    lo, hi = wilson_interval(round(ev["success_rate"] * n), n)
    return {"setting": run.setting, "seed": run.seed, "n": n, "success_rate": ev["success_rate"], "success_lo": lo,
            "success_hi": hi, "collision_rate": ev.get("collision_rate"), "timeout_rate": ev.get("timeout_rate"),
            "mean_return": ev.get("mean_return"), "frames": run.frames, "wall_time_s": run.wall_time_s,
            "run_dir": str(run.path)}


def setting_row(setting: str, runs: Sequence[RunRecord], resamples: int = 10_000,
                common: Sequence[str] = ()) -> dict:
    """Mean and IQM of success over the setting's seeds with bootstrap 95 % intervals."""
    sr = [r.eval["success_rate"] for r in runs]
    cr = [r.eval.get("collision_rate") for r in runs]
    mean_lo, mean_hi = bootstrap_ci(sr, resamples=resamples)
    iqm_lo, iqm_hi = bootstrap_ci(sr, statistic=iqm, resamples=resamples)
    return {"setting": setting, "varied": varied_label(runs[0], common), "seeds": len(runs),
            "episodes_per_seed": ",".join(str(r.eval["n"]) for r in runs),
            "success_mean": sum(sr) / len(sr), "success_mean_lo": mean_lo, "success_mean_hi": mean_hi,
            "success_iqm": iqm(sr), "success_iqm_lo": iqm_lo, "success_iqm_hi": iqm_hi,
            "collision_mean": sum(cr) / len(cr) if None not in cr else None,
            "return_mean": mean_or_none(r.eval.get("mean_return") for r in runs),
            "length_mean": mean_or_none(r.eval.get("mean_length") for r in runs)}


def _write_csv(path: Path, rows: Sequence[Mapping]) -> None:
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def curves_table(columns: Sequence[tuple[str, Sequence[tuple[int, float]]]]) -> list[str]:
    """Markdown rows of learning curves: one row per evaluated frame count, one column per run."""
    frames = sorted({f for _, history in columns for f, _ in history})
    by_run = [dict(history) for _, history in columns]
    rows = [[f, *(fmt(h[f]) if f in h else "" for h in by_run)] for f in frames]
    return md_table(["Frames", *(label for label, _ in columns)], rows)


def markdown(root: Path, settings: Sequence[Mapping], seeds: Sequence[Mapping], incomplete: Sequence[Path],
             common: Sequence[str] = (), curves: Sequence[tuple[str, Sequence[tuple[int, float]]]] = ()) -> str:
    lines = [f"# Aggregate of `{root}`", "",
             "Mean and IQM of the final success rate over seeds, with percentile-bootstrap 95 % intervals over "
             "seeds; per seed, the success rate with its 95 % Wilson interval over that run's episodes.", ""]
    if common and len(settings) > 1:
        lines += ["Common to every run: " + ", ".join(f"`{o}`" for o in common), ""]
    label = (lambda s: s["varied"]) if len(settings) > 1 else (lambda s: s["setting"])
    lines += md_table(
        ["Setting", "Seeds", "SR mean", "95% bootstrap", "SR IQM", "95% bootstrap", "CR mean", "return", "length"],
        [[label(s), s["seeds"], fmt(s["success_mean"]), ci_text((s["success_mean_lo"], s["success_mean_hi"])),
          fmt(s["success_iqm"]), ci_text((s["success_iqm_lo"], s["success_iqm_hi"])), fmt(s["collision_mean"]),
          fmt(s["return_mean"], 1), fmt(s["length_mean"], 1)]
         for s in settings])
    for s in settings:
        rows = [[r["seed"], r["n"], fmt(r["success_rate"]), ci_text((r["success_lo"], r["success_hi"])),
                 fmt(r["collision_rate"]), fmt(r["mean_return"], 2), r["frames"], fmt(r["wall_time_s"], 0)]
                for r in seeds if r["setting"] == s["setting"]]
        rows.append(["**mean**", "", f"**{fmt(s['success_mean'])}**",
                     "bootstrap " + ci_text((s["success_mean_lo"], s["success_mean_hi"])), "", "", "", ""])
        lines += ["", f"## {label(s)}", "",
                  *md_table(["Seed", "n", "SR", "95% Wilson", "CR", "Mean return", "Frames", "Wall s"], rows)]
    if any(history for _, history in curves):
        lines += ["", "## Learning curves", "", "Success rate of each run's in-training evaluations.", "",
                  *curves_table(curves)]
    if incomplete:
        lines += ["", "Runs without a final summary (left out): " + ", ".join(f"`{p}`" for p in incomplete)]
    return "\n".join(lines) + "\n"


def aggregate(root: Path, out_dir: Path | None = None, resamples: int = 10_000) -> dict[str, Path]:
    """Write the aggregate tables of the multirun below ``root``; returns their paths."""
    root = Path(root)
    if not root.is_dir():
        raise ConfigError(f"multirun dir {root} does not exist")
    runs, incomplete = find_runs(root)
    if not runs:
        raise ConfigError(f"no finished runs below {root}; expected <run>/summary.json beside "
                          "<run>/.hydra/overrides.yaml")
    groups = group_runs(runs)
    common = common_overrides(runs)
    settings = [setting_row(k, v, resamples, common) for k, v in groups.items()]
    seeds = [seed_row(r) for v in groups.values() for r in v]
    out = Path(out_dir) if out_dir is not None else root
    out.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out / "aggregate.md", "csv": out / "aggregate.csv", "seeds_csv": out / "aggregate_seeds.csv"}
    names = {s["setting"]: s["varied"] if len(settings) > 1 else s["setting"] for s in settings}  # as headed
    curves = [(f"{names[r.setting]}, seed {r.seed}", r.history) for v in groups.values() for r in v]
    paths["markdown"].write_text(markdown(root, settings, seeds, incomplete, common, curves))
    _write_csv(paths["csv"], settings)
    _write_csv(paths["seeds_csv"], seeds)
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("multirun_dir", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: the multirun dir)")
    parser.add_argument("--resamples", type=int, default=10_000, help="bootstrap resamples")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: aggregate(args.multirun_dir, args.out, args.resamples))


if __name__ == "__main__":
    sys.exit(main())
