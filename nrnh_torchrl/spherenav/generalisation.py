"""The thesis's generalisation tables over seeds: zero-shot (Table 16), warm-up (Table 17), stress sweep (Table 18).

``python -m nrnh_torchrl.spherenav.generalisation zero_shot --agents zoo:a,zoo:b,zoo:c --out <dir>`` runs the
suite on every agent (one seed each; all suites share one worker pool) and writes ``<dir>/<table>.md`` and
``.json``: per configuration each seed's success rate with its 95 % Wilson interval, the IQM and the mean over seeds
with a seed-bootstrap 95 % interval, the pooled rate over all episodes with its Wilson interval, and the thesis's
value with its n. ``--from-results`` rebuilds the tables from the kept ``results.json`` files alone.

The verdict compares intervals: *above* when our pooled interval lies wholly above the thesis's (its Wilson interval
at its n), *below* when wholly below, *level* when they overlap. The stress table adds, per axis, the stable
region, cliff point and breakdown (``evaluation.stress_regions``) of the seed-mean success rate beside Table 18.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.evaluation.compose import evaluate_config
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.evaluation.report import ci_text, fmt, md_table
from nrnh_torchrl.evaluation.stats import bootstrap_ci, iqm
from nrnh_torchrl.evaluation.stress_regions import axis_regions, axis_series
from nrnh_torchrl.evaluation.suite_run import run_suites
from nrnh_torchrl.spherenav.finetune import run_warm_up_task

TABLES = ("zero_shot", "warm_up", "stress_sweep")
RESULTS = "results.json"


def _agent_dir(out: Path, table: str, agent: str) -> Path:
    return out / table / agent.replace("zoo:", "").replace("/", "_")


def run_table(table: str, agents: Sequence[str], out: Path, overrides: Sequence[str] = ()) -> list[dict]:
    """Run suite ``table`` on every agent (``zoo:<name>`` or a checkpoint path) in one worker pool."""
    if table not in TABLES:
        raise ConfigError(f"table={table!r} is invalid; allowed: {', '.join(TABLES)}")
    if not agents:
        raise ConfigError("--agents is empty; give one agent per seed (zoo:<name> or a checkpoint)")
    base = ["plots=false", "trajectories=false"]  # the tables need the rates, not the paths
    jobs = [(evaluate_config(table, [*base, f"checkpoint={a}", *overrides]), _agent_dir(out, table, a))
            for a in agents]
    return run_suites(jobs, fine_tune=run_warm_up_task)


def load_results(out: Path, table: str) -> list[dict]:
    found = sorted((out / table).glob(f"*/{RESULTS}"))
    if not found:
        raise CheckpointError(f"no {table} results under {out / table} (run without --from-results first)")
    return [json.loads(p.read_text()) for p in found]


def _seed_of(result: Mapping) -> str:
    return str(result.get("agent_seed", "?"))


def _rate_cells(metrics: Sequence[Mapping]) -> dict:
    """Seed-level statistics of one configuration: per-seed rates, IQM, mean with bootstrap CI, pooled Wilson."""
    rates = [float(m["success_rate"]) for m in metrics]
    k = sum(round(float(m["success_rate"]) * int(m["n"])) for m in metrics)
    n = sum(int(m["n"]) for m in metrics)
    return {"per_seed": [{"n": int(m["n"]), "success_rate": float(m["success_rate"]),
                          "success_ci": list(m["success_ci"])} for m in metrics],
            "iqm": iqm(rates), "mean": float(np.mean(rates)), "mean_ci": list(bootstrap_ci(rates)),
            "pooled": k / n, "pooled_ci": list(wilson_interval(k, n)), "n": n}


def verdict(ours_ci: Sequence[float], thesis_rate: float | None, thesis_n: int | None,
            thesis_ci: Sequence[float] | None = None) -> str:
    """above / level / below: our pooled interval against the thesis's (its own, or Wilson at its n)."""
    if thesis_rate is None:
        return "—"
    if thesis_ci is None:
        if not thesis_n:
            return "—"
        thesis_ci = wilson_interval(round(thesis_rate * thesis_n), thesis_n)
    if ours_ci[0] > thesis_ci[1]:
        return "above"
    if ours_ci[1] < thesis_ci[0]:
        return "below"
    return "level"


def aggregate(results: Sequence[Mapping]) -> dict:
    """One table's seed-level statistics from the suite results of each agent (same suite, same configurations)."""
    if len({r["suite"] for r in results}) != 1:
        raise ConfigError(f"results of different suites: {sorted({r['suite'] for r in results})}")
    settings = results[0]["settings"]
    thesis = settings.get("thesis") or {}
    rows = []
    for cfg_index, first in enumerate(results[0]["configurations"]):
        same = [r["configurations"][cfg_index] for r in results]
        if any(c["id"] != first["id"] for c in same):
            raise ConfigError(f"configuration {first['id']!r} is not at the same place in every result")
        t = first.get("thesis") or {}
        row = {"id": first["id"], "axis": first.get("axis"), "value": first.get("value"),
               "thesis": t, "thesis_n": t.get("n", thesis.get("n"))}
        if results[0]["kind"] == "warm_up":
            row["before"] = _rate_cells([c["before"] for c in same])
            row["after"] = _rate_cells([c["after"] for c in same])
            tb, ta = t.get("before", {}), t.get("after", {})
            row["verdict_before"] = verdict(row["before"]["pooled_ci"], tb.get("success_rate"), row["thesis_n"])
            row["verdict_after"] = verdict(row["after"]["pooled_ci"], ta.get("success_rate"), row["thesis_n"])
            row["fine_tune_s"] = [c["fine_tune"]["wall_time_s"] for c in same]
        else:
            row.update(_rate_cells(same))
            row["verdict"] = verdict(row["pooled_ci"], t.get("success_rate"), row["thesis_n"], t.get("success_ci"))
        rows.append(row)
    out = {"suite": results[0]["suite"], "kind": results[0]["kind"], "seeds": [_seed_of(r) for r in results],
           "checkpoints": [r["checkpoint"] for r in results], "episodes": results[0]["episodes"],
           "wall_time_s": max(float(r["wall_time_s"]) for r in results), "configurations": rows}
    out["summary"] = _summary(rows, results[0]["kind"])
    if results[0]["suite"] == "stress_sweep":
        out["axes"] = _axes(settings, rows)
    return out


def _summary(rows: Sequence[Mapping], kind: str) -> dict:
    """The table in a few numbers: the mean over configurations of the seed-mean success rate (before and after
    fine-tuning for warm-up), the thesis's mean where it gives every configuration, and the verdicts counted."""
    def mean_of(values: Sequence[float | None]) -> float | None:
        return None if not values or None in values else float(np.mean(values))

    if kind == "warm_up":
        return {phase: {"mean": mean_of([r[phase]["mean"] for r in rows]),
                        "thesis_mean": mean_of([r["thesis"].get(phase, {}).get("success_rate") for r in rows]),
                        "verdicts": _count([r[f"verdict_{phase}"] for r in rows])} for phase in ("before", "after")}
    return {"mean": mean_of([r["mean"] for r in rows]),
            "thesis_mean": mean_of([r["thesis"].get("success_rate") for r in rows]),
            "verdicts": _count([r["verdict"] for r in rows])}


def _count(verdicts: Sequence[str]) -> dict[str, int]:
    return {v: sum(x == v for x in verdicts) for v in ("above", "level", "below")}


def _axes(settings: Mapping, rows: Sequence[Mapping]) -> list[dict]:
    thesis_axes = (settings.get("thesis") or {}).get("axes") or {}
    out = []
    for axis, spec in settings["axes"].items():
        values, srs = axis_series(rows, axis, "mean")
        if not values:
            continue
        reg = axis_regions(values, srs, settings["fixed"][spec["param"]], **(settings.get("regions") or {}))
        out.append({"axis": axis, "label": spec.get("label", axis), "values": values, "ours": reg,
                    "thesis": thesis_axes.get(axis, {})})
    return out


def _seeds_text(cells: Mapping) -> str:
    return "; ".join(f"{fmt(s['success_rate'])} {ci_text(s['success_ci'])}" for s in cells["per_seed"])


def markdown(agg: Mapping) -> str:
    """The table as markdown (one row per configuration; the stress sweep adds the per-axis regions)."""
    seeds = ", ".join(agg["seeds"])
    lines = [f"Suite `{agg['suite']}`, agents of seeds {seeds}, {agg['episodes']} episodes per configuration and "
             f"seed; the longest agent's evaluation took {agg['wall_time_s']:.0f} s. Verdict: our pooled 95 % "
             "interval against the thesis's.", ""]
    if agg["kind"] == "warm_up":
        header = ["Config", "Phase", "SR per seed [95% CI]", "IQM", "mean [seed bootstrap]", "pooled [Wilson]",
                  "thesis SR (n)", "verdict"]
        rows = []
        for r in agg["configurations"]:
            for phase in ("before", "after"):
                c, t = r[phase], r["thesis"].get(phase, {})
                rows.append([r["id"], "zero-shot" if phase == "before" else "after warm-up", _seeds_text(c),
                             fmt(c["iqm"]), f"{fmt(c['mean'])} {ci_text(c['mean_ci'])}",
                             f"{fmt(c['pooled'])} {ci_text(c['pooled_ci'])}",
                             f"{fmt(t.get('success_rate'))} ({r['thesis_n']})", r[f"verdict_{phase}"]])
        lines += md_table(header, rows)
        return "\n".join(lines) + "\n"
    header = ["Config", "Axis", "SR per seed [95% CI]", "IQM", "mean [seed bootstrap]", "pooled [Wilson] (n)",
              "thesis SR (n)", "verdict"]
    rows = [[r["id"], r["axis"] if r.get("value") is None else f"{r['axis']} {r['value']:g}", _seeds_text(r),
             fmt(r["iqm"]), f"{fmt(r['mean'])} {ci_text(r['mean_ci'])}",
             f"{fmt(r['pooled'])} {ci_text(r['pooled_ci'])} ({r['n']})",
             f"{fmt(r['thesis'].get('success_rate'))} ({r['thesis_n']})", r["verdict"]] for r in agg["configurations"]]
    lines += md_table(header, rows)
    means = [r["mean"] for r in agg["configurations"]]
    thesis = [r["thesis"].get("success_rate") for r in agg["configurations"]]
    lines += ["", f"Mean over the {len(means)} configurations: ours {fmt(float(np.mean(means)))}"
              + (f", thesis {fmt(float(np.mean(thesis)))}" if None not in thesis else "") + "."]
    if agg.get("axes"):
        header = ["Axis", "Sweep", "Stable (ours)", "Cliff (ours)", "Breakdown (ours)", "Stable (thesis)",
                  "Cliff (thesis)", "Breakdown (thesis)"]
        rows = [[a["label"], f"{a['values'][0]:g} – {a['values'][-1]:g}",
                 *(", ".join(f"{v:g}" for v in a["ours"][k]) or "None" for k in ("stable", "cliff", "breakdown")),
                 a["thesis"].get("stable", "–"), a["thesis"].get("cliff", "–"), a["thesis"].get("breakdown", "–")]
                for a in agg["axes"]]
        lines += ["", "Per axis, on the seed-mean success rate:", "", *md_table(header, rows)]
    return "\n".join(lines) + "\n"


def write_table(out: Path, table: str) -> tuple[Path, Path]:
    """Aggregate the kept results of ``table`` under ``out`` into ``<table>.json`` and ``<table>.md``."""
    agg = aggregate(load_results(out, table))
    js, md = out / f"{table}.json", out / f"{table}.md"
    js.write_text(json.dumps(agg, indent=1) + "\n")
    md.write_text(markdown(agg))
    return js, md


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m nrnh_torchrl.spherenav.generalisation",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("table", choices=TABLES)
    parser.add_argument("--agents", default="", help="comma-separated zoo:<name> or checkpoint paths, one per seed")
    parser.add_argument("--out", type=Path, default=Path("outputs/generalisation"))
    parser.add_argument("--from-results", action="store_true", help="only rebuild the tables from results.json")
    parser.add_argument("overrides", nargs="*", help="evaluate.py overrides, e.g. episodes=200 workers=2")
    args = parser.parse_intermixed_args(argv)
    try:
        if not args.from_results:
            run_table(args.table, [a for a in args.agents.split(",") if a], args.out, args.overrides)
        js, md = write_table(args.out, args.table)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(md.read_text())
    print(f"written: {md} {js}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
