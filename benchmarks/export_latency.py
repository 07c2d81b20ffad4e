"""Per-decision latency of PyTorch vs TorchScript vs onnxruntime (one thread) for a checkpoint, with ratios.

Exports the checkpoint (an off-policy checkpoint file / run folder, or a perception folder with ``cnn2.pt``) with
``nrnh_torchrl.export`` into ``--out`` (a temporary folder by default) and prints the median and p99 of each
exported file on each backend, and each backend's median relative to PyTorch's (< 1 = faster).

Run: ``python benchmarks/export_latency.py <checkpoint> [--decisions 1000] [--real 0] [--actor FILE] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.export.cli import run_export
from nrnh_torchrl.export.run import ExportCheckError

BACKENDS = ("pytorch", "torchscript", "onnxruntime")


def table(report: dict) -> list[str]:
    graphs = report.get("graphs") or {"policy": report["policy"]}
    head = f"{'file':<13}" + "".join(f"{b + ' median / p99 ms':>34}" for b in BACKENDS) + f"{'ts/pt':>8}{'ort/pt':>8}"
    lines = [head]
    for name, g in graphs.items():
        lat = g["latency"]
        cells = "".join(f"{lat[b]['median_ms']:>22.4f} / {lat[b]['p99_ms']:>8.4f}" for b in BACKENDS)
        base = lat["pytorch"]["median_ms"]
        ratios = "".join(f"{lat[b]['median_ms'] / base:>8.2f}" for b in BACKENDS[1:])
        lines.append(f"{name:<13}{cells}{ratios}")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("checkpoint")
    parser.add_argument("--decisions", type=int, default=1000)
    parser.add_argument("--real", type=int, default=0, help="env decisions to check the files on (0: random only)")
    parser.add_argument("--actor", default=None, help="car actor file (perception folders only)")
    parser.add_argument("--out", default=None, help="export folder (default: a temporary one)")
    args = parser.parse_args()
    opts = {"checkpoint": args.checkpoint, "decisions": args.decisions, "real": args.real}
    if args.actor:
        opts["actor"] = args.actor
    with tempfile.TemporaryDirectory() as tmp:
        opts["out"] = args.out or tmp
        try:
            report = run_export(opts)
        except (ConfigError, CheckpointError, ExportCheckError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
    print(f"{report['kind']} export of {args.checkpoint}: {args.decisions} decisions each, batch 1, 1 thread "
          f"(torch {report['versions']['torch']}, onnxruntime {report['versions']['onnxruntime']})")
    print("\n".join(table(report)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
