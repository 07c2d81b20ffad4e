"""Why SSL reaches (or misses) its gate: ``python -m nrnh_torchrl.nrnh.ssl_gate <multirun dir> [--out <dir>]``.

SSL's learning level A moves by ±0.1 per update, up when real and predicted agree; the phase may end once A has
been at 1.0 for T = 10 updates, which takes 20 agreeing updates in a row from A = 0. For every SSL phase file
(``phases/<n>_ssl.pt``) of the runs below the folder, grouped by their overrides without ``seed``, this writes the
share of updates that agreed (read back from A's history), the longest run of agreeing updates, the highest A and
the update at which the gate was reached (``ssl_gate.md`` and ``ssl_gate.csv``).
"""

from __future__ import annotations

import argparse
import csv
import itertools
import sys
from collections.abc import Sequence
from pathlib import Path

import torch
import yaml

from nrnh_torchrl.core.checkpoint import load_checkpoint
from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.report import fmt, md_table

STEP = 0.1


def agreements(history: Sequence[float]) -> list[bool]:
    """Which updates agreed, from A's history under the ±step rule (at 1.0 an agreeing update stays at 1.0, at 0.0
    a disagreeing one stays at 0.0)."""
    out, previous = [], 0.0
    for value in history:
        out.append(value > previous + 1e-9 or (value >= 1.0 - 1e-9 and previous >= 1.0 - 1e-9))
        previous = value
    return out


def phase_row(path: Path) -> dict:
    result = load_checkpoint(path)["result"]
    history = [float(v) for v in result.get("level_history") or []]
    agree = agreements(history)
    streaks = [len(list(g)) for ok, g in itertools.groupby(agree) if ok]
    return {"updates": len(history), "agree_share": sum(agree) / len(agree) if agree else None,
            "longest_streak": max(streaks, default=0), "max_level": max(history, default=0.0),
            "converged_at_step": result.get("converged_at_step"), "stopped_by": result.get("stopped_by")}


def collect(root: Path) -> list[dict]:
    """One row per SSL phase file; the setting is the run's overrides that not every run shares, without seed."""
    runs = []
    for overrides in sorted(Path(root).rglob(".hydra/overrides.yaml")):
        runs.append((overrides.parent.parent, list(yaml.safe_load(overrides.read_text()) or [])))
    shared = set.intersection(*(set(args) for _, args in runs)) if runs else set()
    rows = []
    for run, args in runs:
        seed = next((a.split("=", 1)[1] for a in args if a.startswith("seed=")), "?")
        setting = " ".join(a for a in args if not a.startswith("seed=") and a not in shared) or "(defaults)"
        for path in sorted((run / "phases").glob("*_ssl.pt")):
            rows.append({"setting": setting, "seed": seed, "run": run.name, **phase_row(path)})
    if not rows:
        raise ConfigError(f"no phases/*_ssl.pt under {root} (run the SSL phase as a multirun first)")
    return rows


def write(root: Path, out: Path) -> dict[str, Path]:
    rows = sorted(collect(root), key=lambda r: (r["setting"], str(r["seed"])))
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "ssl_gate.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    header = ["setting", "seed", "updates", "agreeing updates", "longest agreeing run", "highest A",
              "gate reached at step", "phase ended by"]
    body = [[r["setting"], r["seed"], r["updates"], fmt(r["agree_share"]), r["longest_streak"], fmt(r["max_level"], 1),
             "not reached" if r["converged_at_step"] is None else r["converged_at_step"], r["stopped_by"]]
            for r in rows]
    md = out / "ssl_gate.md"
    md.write_text("\n".join(md_table(header, body)) + "\n")
    return {"markdown": md, "csv": out / "ssl_gate.csv"}


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m nrnh_torchrl.nrnh.ssl_gate", description=__doc__.splitlines()[0])
    parser.add_argument("root", type=Path, help="a multirun folder of SSL runs (phase=ssl ... seed=1,2,3)")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: the multirun folder)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    return report_or_exit(lambda: write(args.root, args.out or args.root))


if __name__ == "__main__":
    sys.exit(main())
