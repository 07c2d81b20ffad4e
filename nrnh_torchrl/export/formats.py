"""Write one module as TorchScript and ONNX, read both back, and check and time them against PyTorch.

The files are loaded back from disk before they are compared, so the report describes what a robot would load.
ONNX goes through torch's TorchScript-based exporter (``dynamo=False``): it needs no ``onnxscript`` and handles
these feed-forward nets; ``onnx.checker`` validates the file and onnxruntime (one thread) runs it.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from torch import nn

from nrnh_torchrl.export.measure import latency_ms, max_abs_diff, parameter_count, peak_memory, weight_bytes

TOLERANCE = 1e-5
OPSET = 17
Inputs = tuple[torch.Tensor, ...]


@dataclass
class Graph:
    """One module to export, its input/output names and the inputs it is checked and timed on.

    ``example`` is one decision (timed); ``random_inputs`` / ``real_inputs`` are checked (``real`` = produced by
    the env). ``batch_axis`` marks a leading batch dimension that the ONNX file keeps dynamic.
    """

    name: str
    module: nn.Module
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    example: Inputs
    random_inputs: list[Inputs]
    real_inputs: list[Inputs] = field(default_factory=list)
    batch_axis: bool = False
    logits: bool = False  # outputs are raw logits: checked against a tolerance scaled by their size (diff_entry)


def as_numpy(outputs: object) -> list[np.ndarray]:
    """A module's output (tensor or tuple of tensors) as a list of numpy arrays."""
    if isinstance(outputs, torch.Tensor):
        outputs = (outputs,)
    return [o.detach().cpu().numpy() for o in outputs]


def feed(names: tuple[str, ...], inputs: Inputs) -> dict[str, np.ndarray]:
    return {n: x.detach().cpu().numpy() for n, x in zip(names, inputs, strict=True)}


def save_torchscript(module: nn.Module, example: Inputs, path: Path) -> torch.jit.ScriptModule:
    """Trace ``module`` on ``example``, save it, and return the copy loaded back from ``path``."""
    with warnings.catch_warnings():  # torch.jit's deprecation notice: TorchScript is the format asked for
        warnings.simplefilter("ignore")
        traced = torch.jit.trace(module, example)
        traced.save(str(path))
        return torch.jit.load(str(path))


def save_onnx(module: nn.Module, graph: Graph, path: Path) -> None:
    """ONNX of ``module`` (the graph's names; batch axis dynamic when it has one), validated by onnx.checker."""
    import onnx

    axes = None
    if graph.batch_axis:
        axes = {n: {0: "batch"} for n in (*graph.input_names, *graph.output_names)}
    with warnings.catch_warnings():  # the legacy-exporter notice: dynamo=False is deliberate (no onnxscript)
        warnings.simplefilter("ignore")
        torch.onnx.export(module, graph.example, str(path), dynamo=False, opset_version=OPSET,
                          input_names=list(graph.input_names), output_names=list(graph.output_names),
                          dynamic_axes=axes)
    onnx.checker.check_model(onnx.load(str(path)))


def ort_session(path: Path) -> object:
    """An onnxruntime CPU session on one thread, sequential execution (what the robot loop uses)."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    opts.inter_op_num_threads = 1
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])


def _torch_run(module: nn.Module, inputs: Inputs) -> list[np.ndarray]:
    with torch.inference_mode():
        return as_numpy(module(*inputs))


def _diff(run_a: object, run_b: object, sets: list[Inputs]) -> tuple[float, float] | None:
    """(max |a − b|, max |b|) over every input set, or None without inputs."""
    if not sets:
        return None
    gaps, refs = [], []
    for x in sets:
        b = run_b(x)
        gaps.append(max_abs_diff(run_a(x), b))
        refs.append(max(float(np.max(np.abs(o))) for o in b))
    return max(gaps), max(refs)


def diff_entry(found: tuple[float, float] | float | None, scaled: bool = False) -> dict:
    """A checked difference: ≤ TOLERANCE absolute, or (``scaled``, raw logits) ≤ TOLERANCE · max(1, max |output|).

    Raw logits of CNN2 reach ~60 and its fc1 sums 82,944 products: float32 PyTorch itself is ~1e-5 away from the
    float64 result there, so an absolute 1e-5 would test rounding noise; probabilities, case vectors and actions
    (what the robot acts on) are always held to the absolute tolerance.
    """
    if found is None:
        return {"max_abs_diff": None, "within_tolerance": None}
    gap, ref = found if isinstance(found, tuple) else (found, 0.0)
    tol = TOLERANCE * max(1.0, ref) if scaled else TOLERANCE
    entry = {"max_abs_diff": gap, "within_tolerance": bool(gap <= tol)}
    if scaled:
        entry |= {"tolerance": tol, "max_abs_output": ref, f"within_{TOLERANCE:g}_absolute": bool(gap <= TOLERANCE)}
    return entry


def export_graph(graph: Graph, out_dir: Path, decisions: int) -> dict:
    """Write ``<name>.pt`` and ``<name>.onnx`` and return their report: size, memory, latency, output differences."""
    module = graph.module.eval()
    ts_path, onnx_path = out_dir / f"{graph.name}.pt", out_dir / f"{graph.name}.onnx"
    scripted = save_torchscript(module, graph.example, ts_path)
    save_onnx(module, graph, onnx_path)
    session = ort_session(onnx_path)

    def run_torch(x: Inputs) -> list[np.ndarray]:
        return _torch_run(module, x)

    def run_ts(x: Inputs) -> list[np.ndarray]:
        return _torch_run(scripted, x)

    def run_ort(x: Inputs) -> list[np.ndarray]:
        return session.run(list(graph.output_names), feed(graph.input_names, x))

    example_feed = feed(graph.input_names, graph.example)

    def time_torch(m: nn.Module) -> dict[str, float]:
        with torch.inference_mode():
            return latency_ms(lambda: m(*graph.example), decisions)

    diffs = {name: {which: diff_entry(_diff(run, run_torch, sets), graph.logits)
                    for which, sets in (("random", graph.random_inputs), ("real", graph.real_inputs))}
             for name, run in (("torchscript", run_ts), ("onnxruntime", run_ort))}
    return {
        "files": {"torchscript": ts_path.name, "onnx": onnx_path.name},
        "file_bytes": {"torchscript": ts_path.stat().st_size, "onnx": onnx_path.stat().st_size},
        "inputs": {n: {"shape": list(x.shape), "dtype": str(x.dtype).removeprefix("torch.")}
                   for n, x in zip(graph.input_names, graph.example, strict=True)},
        "outputs": list(graph.output_names),
        "parameter_count": parameter_count(module),
        "weight_bytes": weight_bytes(module),
        "peak_memory": {"pytorch": peak_memory(module, graph.example),
                        "torchscript": peak_memory(scripted, graph.example), "onnxruntime": None},
        "latency": {"pytorch": time_torch(module), "torchscript": time_torch(scripted),
                    "onnxruntime": latency_ms(lambda: session.run(None, example_feed), decisions)},
        "diff_vs_pytorch": diffs,
        "checked_decisions": {"random": _count(graph, graph.random_inputs), "real": _count(graph, graph.real_inputs)},
    }


def _count(graph: Graph, sets: list[Inputs]) -> int:
    return sum(int(x[0].shape[0]) for x in sets) if graph.batch_axis else len(sets)


def failed_checks(report: dict, prefix: str = "") -> list[str]:
    """Every ``within_tolerance: false`` entry of a report, as a dotted path with its value."""
    bad = []
    for key, value in report.items():
        if isinstance(value, dict):
            if value.get("within_tolerance") is False:
                bad.append(f"{prefix}{key}: max |diff| {value['max_abs_diff']:.3g} > "
                           f"{value.get('tolerance', TOLERANCE):.3g}")
            else:
                bad.extend(failed_checks(value, f"{prefix}{key}."))
    return bad
