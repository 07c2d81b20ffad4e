"""Export jobs: a SphereNav / off-policy checkpoint, or the car's perception + actor, into files + a report.

Each job writes TorchScript and ONNX files and ``export_report.json`` into ``out_dir`` and raises
:class:`ExportCheckError` (after writing the report) when an exported file's outputs differ from PyTorch's by
more than ``TOLERANCE`` — a file that does not reproduce the policy must not reach a robot silently.
"""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from pathlib import Path

import torch
from torch import nn

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.plain import plain
from nrnh_torchrl.export.car import (
    RANDOM_ACTOR,
    CarDecision,
    car_actor,
    car_graphs,
    check_actor,
    load_perception,
    real_car_inputs,
)
from nrnh_torchrl.export.formats import TOLERANCE, diff_entry, export_graph, failed_checks
from nrnh_torchrl.export.measure import MEMORY_METHOD, one_thread, weight_bytes
from nrnh_torchrl.export.policy import eval_policy_actions, load_policy, policy_graph
from nrnh_torchrl.export.quantize import quantization_report, quantized_actor
from nrnh_torchrl.nrnh.perception.report import write_json

REPORT = "export_report.json"
LATENCY_METHOD = ("one decision (batch 1) per call, time.perf_counter_ns, 20 warm-up calls; torch.set_num_threads(1), "
                  "onnxruntime intra/inter-op threads 1, sequential execution, CPUExecutionProvider")
TOLERANCE_RULE = ("max |exported - PyTorch| <= tolerance for actions, case vectors and probabilities; raw logits "
                  "(cnn1, cnn2 files) <= tolerance * max(1, max |logit|), their absolute check is recorded beside it")
CAR_LATENCY_TARGET_MS = 2.0
CAR_WEIGHT_TARGET_BYTES = 1_000_000  # 1 MB (decimal)


class ExportCheckError(RuntimeError):
    """An exported file does not reproduce PyTorch's outputs within the tolerance."""


def _header(kind: str, decisions: int) -> dict:
    import onnx
    import onnxruntime

    return {"kind": kind, "tolerance": TOLERANCE, "tolerance_rule": TOLERANCE_RULE, "decisions_timed": decisions,
            "latency_method": LATENCY_METHOD, "memory_method": MEMORY_METHOD,
            "versions": {"torch": torch.__version__, "onnx": onnx.__version__, "onnxruntime": onnxruntime.__version__,
                         "python": platform.python_version()},
            "machine": platform.machine(), "cpu": _cpu_model(), "cpu_count": os.cpu_count(),
            "load_average_1min_at_start": round(os.getloadavg()[0], 2)}


def _cpu_model() -> str | None:
    """The CPU's model name (Linux), so latencies can be read against the machine that produced them."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or None


def _finish(report: dict, out_dir: Path) -> dict:
    failures = failed_checks(report)
    report["ok"], report["failures"], report["out_dir"] = not failures, failures, str(out_dir)
    write_json(out_dir / REPORT, report)
    if failures:
        raise ExportCheckError(f"exported outputs differ from PyTorch by more than {TOLERANCE:g} (report "
                               f"{out_dir / REPORT}): " + "; ".join(failures))
    return report


def export_policy(checkpoint: str | Path, out_dir: str | Path, decisions: int = 1000, quantize: bool = False,
                  real: int = 300, seed: int = 0) -> dict:
    """Export an off-policy checkpoint (file or run dir) as ``policy.pt`` / ``policy.onnx`` + report."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    policy = load_policy(checkpoint, seed=seed)
    try:
        with one_thread():
            graph = policy_graph(policy, real, seed)
            cfg = policy.checkpoint.config
            report = _header("policy", decisions) | {
                "checkpoint": str(policy.checkpoint.path), "frames": policy.checkpoint.frames,
                "algo": cfg["algo"]["name"], "env": cfg["env"].get("name"),
                # what deploy/robot_loop.py --sim rebuilds to drive the exported policy in simulation
                "env_config": {"id": cfg["env"]["id"], "params": plain(cfg["env"].get("params")) or {}},
                "hidden_sizes": list(cfg["algo"]["hidden_sizes"]), "observation_normalisation": policy.normalisation,
                "real_inputs": f"{real} observations of env {cfg['env'].get('name')!r} under uniformly random actions",
            }
            with torch.inference_mode():
                mine = [policy.module(*x) for x in (*graph.random_inputs, *graph.real_inputs)]
            theirs = [eval_policy_actions(policy.agent, x[0]) for x in (*graph.random_inputs, *graph.real_inputs)]
            gap = max(float((a - b).abs().max()) for a, b in zip(mine, theirs))
            report["deployed_vs_eval_policy"] = diff_entry(gap) | {
                "what": "the exported nn.Module vs the training stack (frozen VecNormV2 + parts.eval_policy)"}
            report["policy"] = export_graph(graph, out_dir, decisions)
            report["quantized"] = (quantization_report(graph, quantized_actor(graph.module), out_dir, decisions,
                                                       "actor MLP (all Linear layers)") if quantize else None)
    finally:
        policy.close()
    return _finish(report, out_dir)


def _as_model(model: nn.Module | str | Path | None) -> tuple[nn.Module | None, dict]:
    if model is None or isinstance(model, nn.Module):
        return (None if model is None else model.eval()), {}
    return load_perception(model)


def export_car(cnn2: nn.Module | str | Path, actor: nn.Module | None, out_dir: str | Path,
               cnn1: nn.Module | str | Path | None = None, *, decisions: int = 1000, quantize: bool = False,
               real: int = 20, seed: int = 0, vector: str = "onehot", view_size: Sequence[int] = (150, 150),
               actor_label: str | None = None, layout: str = "car_static_a") -> dict:
    """Export the car's decision path; ``actor`` is any module mapping the 6-float input (10 with the previous
    action) to an action in [-1, 1].

    ``actor=None`` exports a randomly initialised 250-200-1 actor (and says so). ``cnn2`` / ``cnn1`` are modules or
    perception weights files. ``real`` decisions of the car env (views rendered every step) check the files on
    real camera views as well as on random ones.
    """
    cnn2_model, cnn2_record = _as_model(cnn2)
    cnn1_model, cnn1_record = _as_model(cnn1)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    label = actor_label or ("given nn.Module" if actor is not None else RANDOM_ACTOR)
    actor = car_actor(seed=seed) if actor is None else actor.eval()
    try:
        n_in = check_actor(actor)
    except ValueError as exc:
        raise ConfigError(str(exc)) from exc
    with one_thread():
        real_inputs = real_car_inputs(real, seed, layout, view_size, n_in) if real > 0 else []
        graphs = car_graphs(cnn2_model, actor, cnn1_model, cnn1_record.get("input_size"), view_size, real_inputs,
                            seed, vector)
        report = _header("car", decisions) | {
            "cnn2": str(cnn2) if not isinstance(cnn2, nn.Module) else "given nn.Module",
            "cnn1": None if cnn1 is None else (str(cnn1) if not isinstance(cnn1, nn.Module) else "given nn.Module"),
            "actor": label, "actor_inputs": n_in, "collision_case_vector": vector,
            "cnn2_test_accuracy": cnn2_record.get("test_accuracy"),
            "cnn1_test_accuracy": cnn1_record.get("test_accuracy"),
            "real_inputs": f"{len(real_inputs)} decisions of CarSearch layout {layout!r} (random macro actions, views "
                           "rendered every step)",
            "graphs": {name: export_graph(g, out_dir, decisions) for name, g in graphs.items()},
        }
        report["targets"] = _car_targets(report["graphs"]["car_decision"], cnn2_model, actor)
        if quantize:
            decision = graphs["car_decision"]
            q = CarDecision(cnn2_model, quantized_actor(actor), decision.module.size, vector, view_size,
                            previous_action=decision.module.previous_action)
            report["quantized"] = quantization_report(decision, q, out_dir, decisions, "actor MLP only (CNN2 float)")
        else:
            report["quantized"] = None
    return _finish(report, out_dir)


def _car_targets(decision: dict, cnn2: nn.Module, actor: nn.Module) -> dict:
    lat = {k: v["median_ms"] for k, v in decision["latency"].items()}
    size = weight_bytes(cnn2) + weight_bytes(actor)
    return {
        "decision_latency_ms": {"target": CAR_LATENCY_TARGET_MS, "median": lat,
                                "met": {k: v <= CAR_LATENCY_TARGET_MS for k, v in lat.items()}},
        "weight_bytes_cnn2_plus_actor": {"target": CAR_WEIGHT_TARGET_BYTES, "float32": size,
                                         "met": size <= CAR_WEIGHT_TARGET_BYTES},
        "note": ("CNN2 as specified (Table 2) has most of its parameters in fc1 (64·36·36 → 120); a smaller trained "
                 "CNN2 (e.g. a smaller perception.cnn2.input_size) exports with cnn2=<its cnn2.pt>; none was trained, "
                 "so none is reported"),
    }
