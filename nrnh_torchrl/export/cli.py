"""``python -m nrnh_torchrl.export checkpoint=<path> [out=<dir>] [quantize=true] [decisions=1000] ...``.

``checkpoint=`` is an off-policy checkpoint file or run folder (→ ``policy.pt/.onnx``), or a perception folder
holding ``cnn2.pt`` (and ``cnn1.pt``) (→ the car's files; ``actor=`` adds a trained actor). Wrong input is one
``error:`` line and exit status 2; exported outputs that do not match PyTorch are exit status 1.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.zoo.manifest import is_zoo

USAGE = ("usage: python -m nrnh_torchrl.export checkpoint=<ckpt file | run dir | perception dir> [out=<dir>] "
         "[quantize=true|false] [decisions=1000] [real=<n>] [seed=0] [actor=<file>] [vector=onehot|probs] "
         "[cnn2=<another trained cnn2.pt, e.g. a smaller variant>]")


def _int(low: int) -> Callable[[str, str], int]:
    def parse(key: str, raw: str) -> int:
        try:
            value = int(raw)
        except ValueError:
            value = low - 1
        if value < low:
            raise ConfigError(f"{key}={raw!r} is invalid; expected an integer >= {low}")
        return value

    return parse


def _bool(key: str, raw: str) -> bool:
    value = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}.get(raw.lower())
    if value is None:
        raise ConfigError(f"{key}={raw!r} is invalid; expected true or false")
    return value


def _choice(*allowed: str) -> Callable[[str, str], str]:
    def parse(key: str, raw: str) -> str:
        if raw not in allowed:
            raise ConfigError(f"{key}={raw!r} is invalid; allowed: {', '.join(allowed)}")
        return raw

    return parse


def _path(key: str, raw: str) -> str:
    if not raw:
        raise ConfigError(f"{key}= is empty; expected a path")
    return raw


KEYS: dict[str, Callable[[str, str], object]] = {
    "checkpoint": _path, "out": _path, "quantize": _bool, "decisions": _int(1), "real": _int(0), "seed": _int(0),
    "actor": _path, "vector": _choice("onehot", "probs"), "cnn2": _path,
}


def parse_args(argv: Sequence[str]) -> dict:
    """``key=value`` tokens → typed options; ConfigError naming the bad token and what is allowed."""
    opts: dict = {}
    for token in argv:
        key, sep, raw = token.partition("=")
        if not sep:
            raise ConfigError(f"argument {token!r} is not key=value; allowed keys: {', '.join(KEYS)}")
        if key not in KEYS:
            raise ConfigError(f"unknown key {key!r}; allowed: {', '.join(KEYS)}")
        opts[key] = KEYS[key](key, raw)
    if "checkpoint" not in opts:
        raise ConfigError("checkpoint= is required (an off-policy checkpoint file or run folder, or a perception "
                          "folder with cnn2.pt)")
    return opts


def is_perception_dir(path: Path) -> bool:
    return path.is_dir() and (path / "cnn2.pt").exists()


def zoo_options(opts: dict) -> dict:
    """``checkpoint=zoo:<name>``: the entry's verified files (a tri-fold car agent exports its CNN1 / CNN2 with its
    actor); the export goes to ``outputs/export/<name>`` unless ``out=`` says otherwise, never into ``zoo/``."""
    from nrnh_torchrl.zoo.manifest import resolve

    entry, agent = resolve(opts["checkpoint"])
    out = {**opts, "out": opts.get("out", str(Path("outputs") / "export" / entry.name))}
    if entry.kind == "trifold":
        entry.path("cnn1"), entry.path("cnn2")
        return {**out, "checkpoint": str(agent.parent), "actor": opts.get("actor", str(agent))}
    if entry.kind != "offpolicy":
        raise ConfigError(f"checkpoint=zoo:{entry.name} is a {entry.kind} agent; the export takes off-policy and "
                          "tri-fold agents")
    return {**out, "checkpoint": str(agent)}


def run_export(opts: dict) -> dict:
    """Dispatch parsed options to the policy or the car export; returns the report."""
    from nrnh_torchrl.export.car import load_actor
    from nrnh_torchrl.export.run import export_car, export_policy

    if is_zoo(opts["checkpoint"]):
        opts = zoo_options(opts)
    target = Path(opts["checkpoint"]).expanduser()
    common = {"decisions": opts.get("decisions", 1000), "quantize": opts.get("quantize", False),
              "seed": opts.get("seed", 0)}
    if is_perception_dir(target):
        out = Path(opts.get("out", target / "export"))
        actor = load_actor(opts["actor"]) if "actor" in opts else None
        cnn1 = target / "cnn1.pt" if (target / "cnn1.pt").exists() else None
        cnn2 = Path(opts["cnn2"]).expanduser() if "cnn2" in opts else target / "cnn2.pt"
        return export_car(cnn2, actor, out, cnn1, real=opts.get("real", 20),
                          vector=opts.get("vector", "onehot"), actor_label=opts.get("actor"), **common)
    for key in ("actor", "vector", "cnn2"):
        if key in opts:
            raise ConfigError(f"{key}= applies to a perception folder (with cnn2.pt); checkpoint={target} is not one")
    run_dir = target if target.is_dir() else (target.parent.parent if target.parent.name == "checkpoints"
                                               else target.parent)
    out = Path(opts.get("out", run_dir / "export"))
    return export_policy(target, out, real=opts.get("real", 300), **common)


def summary_lines(report: dict) -> list[str]:
    """One line per exported file: median / p99 latency of PyTorch, TorchScript, onnxruntime and the ONNX diff."""
    graphs = report.get("graphs") or {"policy": report["policy"]}
    lines = []
    for name, g in graphs.items():
        lat = g["latency"]
        cells = "  ".join(f"{k} {v['median_ms']:.3f}/{v['p99_ms']:.3f} ms" for k, v in lat.items())
        d = g["diff_vs_pytorch"]["onnxruntime"]
        lines.append(f"{name:<13} {g['parameter_count']:>10,d} params {g['weight_bytes']:>11,d} B  {cells}  "
                     f"onnx |diff| random {d['random']['max_abs_diff']} real {d['real']['max_abs_diff']}")
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    from nrnh_torchrl.export.run import REPORT, ExportCheckError

    argv = sys.argv[1:] if argv is None else list(argv)
    if argv in (["-h"], ["--help"]):
        print(USAGE)
        return 0
    try:
        opts = parse_args(argv)
        report = run_export(opts)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        return 2
    except ExportCheckError as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        return 1
    print("median/p99 per decision, 1 thread:")
    for line in summary_lines(report):
        print("  " + line)
    print(f"report: {Path(report['out_dir']) / REPORT}")
    return 0
