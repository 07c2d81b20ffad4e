"""The tri-fold run's printed table: per phase, the paper's Table 4 quantities and the evaluated success."""

from __future__ import annotations

from collections.abc import Mapping


def _fmt(v: object, spec: str = ".3f") -> str:
    return "-" if v is None else format(v, spec) if isinstance(v, float) else str(v)


def phase_table(summary: Mapping) -> str:
    """Markdown table, one row per phase, then the final evaluation line."""
    rows = ["| phase | algo | steps | episodes | buffer at convergence | stopped by | A final | sigma(A) | "
            "CPU (cores) | reaction ms | eval success [95% CI] |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in summary["phase_results"]:
        ev = r["eval"]
        lo, hi = ev["success_ci"]
        rows.append(f"| {r['name']} | {r['algo']} | {r['steps']} | {r['episodes']} | {_fmt(r['converged_at_step'])} | "
                    f"{r['stopped_by']} | {r['level_final']:.3f} | {r['oscillation']:.4f} | {r['cpu_util']:.2f} | "
                    f"{_fmt(r['reaction_delay_ms'], '.2f')} | {ev['success_rate']:.2f} [{lo:.2f}, {hi:.2f}] "
                    f"(n={ev['n']}) |")
    ev = summary["eval"]
    rows.append("")
    rows.append(f"final: success {ev['success_rate']:.2f} [{ev['success_ci'][0]:.2f}, {ev['success_ci'][1]:.2f}] "
                f"over n={ev['n']}, mean return {ev['mean_return']:.2f}, mean length {ev['mean_length']:.1f}, "
                f"{summary['frames']} steps, {summary['wall_time_s']:.0f} s")
    return "\n".join(rows)
