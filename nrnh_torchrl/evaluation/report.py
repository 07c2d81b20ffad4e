"""CSV and markdown tables of a suite's results, shaped like thesis Tables 16–18 with the thesis's values beside.

Every rate comes with its true n and 95 % Wilson interval; the thesis columns say which n its values had
(Table 16's intervals correspond to 200 episodes).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from nrnh_torchrl.evaluation.failures import FAILURE_KINDS
from nrnh_torchrl.evaluation.robustness import DEFAULT_FRACTIONS, robustness_summary
from nrnh_torchrl.evaluation.stress_regions import axis_regions, axis_series

RATES = ("success", "collision", "timeout")
MEANS = ("mean_return", "std_return", "mean_length", "mean_path_length")
THESIS_KEYS = ("success_rate", "collision_rate", "timeout_rate", "mean_return", "mean_length")


def fmt(x: object, nd: int = 3) -> str:
    """A number with ``nd`` decimals; '–' for a missing one."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    return f"{x:.{nd}f}" if isinstance(x, float | int) and not isinstance(x, bool) else str(x)


def ci_text(pair: Sequence[float] | None) -> str:
    return "–" if not pair else f"[{pair[0]:.3f}, {pair[1]:.3f}]"


def _signed(x: float | None) -> str:
    return "–" if x is None else f"{x:+.3f}"


def write_md_csv(out: Path, stem: str, markdown: str, rows: Sequence[Mapping]) -> dict[str, Path]:
    """Write ``<stem>.md`` and ``<stem>.csv`` (one row per mapping, its keys as the header) in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = {"markdown": out / f"{stem}.md", "csv": out / f"{stem}.csv"}
    paths["markdown"].write_text(markdown)
    with open(paths["csv"], "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return paths


def md_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> list[str]:
    """Markdown table lines."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]


def phases(row: Mapping) -> list[tuple[str, Mapping]]:
    """(phase, metrics) of a result row: one phase for evaluation suites, before/after for warm-up."""
    if "before" in row:
        return [("before", row["before"]), ("after", row["after"])]
    return [("", row)]


# ------------------------------------------------------------------------------------------------ CSV
def csv_rows(result: Mapping) -> list[dict]:
    """One flat row per configuration and phase: rates with intervals, means, failures, thesis values."""
    out = []
    for row in result["configurations"]:
        for phase, m in phases(row):
            flat = {"suite": result["suite"], "id": row["id"], "axis": row["axis"], "value": row.get("value"),
                    "phase": phase, "seed": row["seed"] if phase != "after" else row.get("after_seed"), "n": m["n"]}
            for r in RATES:
                flat[f"{r}_rate"] = m[f"{r}_rate"]
                flat[f"{r}_lo"], flat[f"{r}_hi"] = m[f"{r}_ci"]
            flat.update({k: m.get(k) for k in MEANS})
            failures = m.get("failures") or {}  # the car's episodes have no failure kinds
            flat.update({f"failures_{k}": failures.get(k) for k in FAILURE_KINDS})
            thesis = row.get("thesis") or {}
            thesis = thesis.get(phase, {}) if phase else thesis
            flat.update({f"thesis_{k}": thesis.get(k) for k in THESIS_KEYS})
            flat["thesis_n"] = (row.get("thesis") or {}).get("n")
            flat["wall_time_s"] = row.get("wall_time_s")
            out.append(flat)
    return out


def write_csv(result: Mapping, path: Path) -> Path:
    rows = csv_rows(result)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]) if rows else ["suite"])
        writer.writeheader()
        writer.writerows(rows)
    return path


# ------------------------------------------------------------------------------------------------ markdown
def _ours(m: Mapping) -> list[str]:
    return [str(m["n"]), fmt(m["success_rate"]), ci_text(m["success_ci"]), fmt(m["collision_rate"]),
            fmt(m["timeout_rate"]), fmt(m["mean_return"], 2), fmt(m["mean_length"], 1),
            fmt(m.get("mean_path_length"), 2)]


OURS_HEADER = ["n", "SR", "95% CI", "CR", "Timeout", "Avg return", "Avg length", "Path (m)"]


def zero_shot_table(result: Mapping) -> list[str]:
    """Table 16: per configuration, ours beside the thesis's."""
    header = ["Config", "Axis", *OURS_HEADER, "Thesis SR", "Thesis CI", "Thesis CR", "Thesis TO", "Thesis return",
              "Thesis length"]
    rows = []
    for row in result["configurations"]:
        t = row.get("thesis") or {}
        rows.append([row["id"], row["axis"], *_ours(row), fmt(t.get("success_rate")), ci_text(t.get("success_ci")),
                     fmt(t.get("collision_rate")), fmt(t.get("timeout_rate")), fmt(t.get("mean_return"), 2),
                     fmt(t.get("mean_length"), 1)])
    return md_table(header, rows)


def stress_table(result: Mapping) -> list[str]:
    """The 24 stress configurations with the per-configuration values §4.7 states."""
    header = ["Config", "Axis", "Value", *OURS_HEADER, "Thesis SR", "Thesis CR", "Thesis TO"]
    rows = []
    for row in result["configurations"]:
        t = row.get("thesis") or {}
        rows.append([row["id"], row.get("description") or row["axis"], fmt(row.get("value"), 2), *_ours(row),
                     fmt(t.get("success_rate")), fmt(t.get("collision_rate")), fmt(t.get("timeout_rate"))])
    return md_table(header, rows)


def _values(vs: Sequence[float]) -> str:
    return ", ".join(f"{v:g}" for v in vs) if vs else "None"


def stress_summary_table(result: Mapping) -> list[str]:
    """Table 18: stable region, cliff point and breakdown per axis, ours (rule in stress_regions) and thesis."""
    settings = result["settings"]
    regions_cfg = settings.get("regions") or {}
    thesis_axes = (settings.get("thesis") or {}).get("axes") or {}
    header = ["Axis", "Sweep", "Stable (ours)", "Cliff (ours)", "Breakdown (ours)", "Stable (thesis)", "Cliff (thesis)",
              "Breakdown (thesis)"]
    rows = []
    for axis, spec in settings["axes"].items():
        values, srs = axis_series(result["configurations"], axis)
        if not values:
            continue
        reg = axis_regions(values, srs, settings["fixed"][spec["param"]], **regions_cfg)
        t = thesis_axes.get(axis, {})
        rows.append([spec.get("label", axis), f"{values[0]:g} – {values[-1]:g}", _values(reg["stable"]),
                     _values(reg["cliff"]), _values(reg["breakdown"]), t.get("stable", "–"), t.get("cliff", "–"),
                     t.get("breakdown", "–")])
    return md_table(header, rows)


def robustness_table(result: Mapping) -> list[str]:
    """Per perturbation axis: the unperturbed success and the strength at which each fraction of it is lost."""
    rows_in = robustness_summary(result)
    fractions = list(rows_in[0]["falls_below"]) if rows_in else list(DEFAULT_FRACTIONS)
    header = ["Axis", "Strengths", "SR at 0", *(f"SR < {f:g} × SR at 0 from" for f in fractions)]
    rows = []
    for r in rows_in:
        unit = f" {r['unit']}" if r["unit"] else ""
        cells = [("none swept" if v is None else f"{v:g}{unit}") for v in r["falls_below"].values()]
        rows.append([r["label"], ", ".join(f"{v:g}" for v in r["strengths"]) + unit, fmt(r["reference"]), *cells])
    return md_table(header, rows)


def warm_up_table(result: Mapping) -> list[str]:
    """Table 17: before/after fine-tuning with ΔSR and ΔCR, ours beside the thesis's."""
    header = ["Config", "Phase", "n", "SR", "SR 95% CI", "CR", "CR 95% CI", "Avg return", "ΔSR", "ΔCR",
              "Thesis SR", "Thesis CR", "Thesis return", "Thesis ΔSR", "Thesis ΔCR"]
    rows = []
    for row in result["configurations"]:
        t = row.get("thesis") or {}
        tb, ta = t.get("before", {}), t.get("after", {})
        for phase, m in phases(row):
            after = phase == "after"
            tm = ta if after else tb
            t_dsr = ta["success_rate"] - tb["success_rate"] if after and ta and tb else None
            t_dcr = ta["collision_rate"] - tb["collision_rate"] if after and ta and tb else None
            rows.append([row["id"], "After warm-up" if after else "Zero-shot", m["n"], fmt(m["success_rate"]),
                         ci_text(m["success_ci"]), fmt(m["collision_rate"]), ci_text(m["collision_ci"]),
                         fmt(m["mean_return"], 2), _signed(row["delta_success_rate"]) if after else "–",
                         _signed(row["delta_collision_rate"]) if after else "–", fmt(tm.get("success_rate")),
                         fmt(tm.get("collision_rate")), fmt(tm.get("mean_return"), 1), _signed(t_dsr), _signed(t_dcr)])
    return md_table(header, rows)


def warm_up_facts(result: Mapping) -> list[str]:
    header = ["Config", "Fine-tuned on", "Gradient steps", "Frames", "Replay start", "Fill frames", "Fine-tune (s)",
              "Checkpoint (in the suite's folder)"]
    rows = [[r["id"], r["source"], r["fine_tune"]["gradient_steps"], r["fine_tune"]["frames"],
             r["fine_tune"]["replay_start"], r["fine_tune"]["fill_frames"], fmt(r["fine_tune"]["wall_time_s"], 0),
             r["fine_tune"]["checkpoint"]] for r in result["configurations"]]
    return md_table(header, rows)


def failure_table(result: Mapping) -> list[str]:
    """Failure kinds per configuration (rules in nrnh_torchrl/evaluation/failures.py)."""
    header = ["Config", "Phase", "n", "Failed", *FAILURE_KINDS]
    rows = []
    for row in result["configurations"]:
        for phase, m in phases(row):
            counts = m["failures"]
            rows.append([row["id"], phase or "–", m["n"], sum(counts.values()), *(counts[k] for k in FAILURE_KINDS)])
    return md_table(header, rows)


def actions_line(result: Mapping) -> str:
    """How the actions were chosen (results written before ``action_selection`` existed used the mean)."""
    sel = result.get("action_selection") or {"kind": "mean"}
    if sel["kind"] == "mean":
        return "deterministic actions"
    return (f"critic-guided deterministic actions (best of {sel['candidates']} candidates by min Q, "
            f"spread {sel['spread']}, seed {sel['seed']})")


def markdown_report(result: Mapping) -> str:
    kind, name = result["kind"], result["suite"]
    thesis = result["settings"].get("thesis") or {}
    source = thesis.get("source", "–")
    lines = [f"# Suite `{name}`", "",
             f"- checkpoint: `{result['checkpoint']}` ({result['checkpoint_frames']} frames, trained on "
             f"`{result['trained_env']}`, algo `{result['algo']}`)",
             f"- episodes per configuration: {result['episodes']}; base seed {result['seed']} "
             f"(per-configuration seeds: nrnh_torchrl/evaluation/suites.py); {actions_line(result)}",
             f"- workers: {result['workers']}; suite wall time: {result['wall_time_s']:.1f} s",
             f"- thesis values: {source}, "
             f"n = {thesis.get('n', '–')} per configuration", ""]
    if kind == "warm_up":
        lines += ["## Warm-up fine-tuning (Table 17)", "", *warm_up_table(result), "", *warm_up_facts(result), ""]
    elif "robustness" in result["settings"]:
        lines += ["## Robustness by perturbation axis", "", *robustness_table(result), "",
                  "## Configurations", "", *stress_table(result), ""]
    elif "axes" in result["settings"]:
        lines += ["## Stress sweep by axis (Table 18)", "", *stress_summary_table(result), "",
                  "## Stress sweep configurations", "", *stress_table(result), ""]
    else:
        # zero_shot, unseen, trained_env, curriculum_stages: one row per configuration
        lines += [f"## Configurations, beside thesis {source}", "", *zero_shot_table(result), ""]
    if all("failures" in m for row in result["configurations"] for _, m in phases(row)):
        lines += ["## Failure kinds", "", *failure_table(result), ""]
    return "\n".join(lines)


def write_report(result: Mapping, out_dir: Path) -> list[Path]:
    """``results.csv`` and ``report.md`` in ``out_dir``."""
    out_dir = Path(out_dir)
    md = out_dir / "report.md"
    md.write_text(markdown_report(result))
    return [write_csv(result, out_dir / "results.csv"), md]
