"""Optional dynamic int8 quantisation of the actor's Linear layers, and what it changes.

Dynamic quantisation stores Linear weights as int8 and quantises activations per call, so it needs no
calibration data. The output change is measured here; the change in task success is not (it needs episodes on
the car task): the report carries ``success_rate_change: null`` until someone evaluates the quantized actor.
"""

from __future__ import annotations

import copy
import io
import warnings
from pathlib import Path

import numpy as np
import torch
from torch import nn

from nrnh_torchrl.export.formats import Graph, as_numpy, save_torchscript
from nrnh_torchrl.export.measure import latency_ms, max_abs_diff

SUCCESS_NOTE = ("not measured by the export: evaluate the quantized actor on the car task (evaluate.py) and fill "
                "in the success-rate change")


def quantized_actor(module: nn.Module, per_channel: bool = True) -> nn.Module:
    """A copy of ``module`` with every ``nn.Linear`` dynamically quantised to int8 (the original is untouched).

    Per-channel weight scales by default: on the stage-1 SAC actor (256-256) one scale per tensor moved actions by
    up to 0.39, one per output row by up to 0.12, at the same speed.
    """
    from torch.ao.quantization import default_dynamic_qconfig, per_channel_dynamic_qconfig, quantize_dynamic

    qconfig = per_channel_dynamic_qconfig if per_channel else default_dynamic_qconfig
    with warnings.catch_warnings():  # torch.ao's deprecation notice; it still is torch's dynamic quantiser
        warnings.simplefilter("ignore")
        return quantize_dynamic(copy.deepcopy(module).eval(), {nn.Linear: qconfig}, dtype=torch.qint8)


def state_dict_bytes(module: nn.Module) -> int:
    """Serialized size of the module's state dict (counts int8 packed weights, which ``parameters()`` hides)."""
    buf = io.BytesIO()
    torch.save(module.state_dict(), buf)
    return buf.getbuffer().nbytes


def quantization_report(graph: Graph, quantized: nn.Module, out_dir: Path, decisions: int,
                        quantized_part: str) -> dict:
    """int8 vs float32 on the graph's inputs: output difference, latency, state-dict bytes; saves TorchScript."""
    module = graph.module.eval()

    def diff(sets: list[tuple[torch.Tensor, ...]], mean: bool = False) -> float | None:
        if not sets:
            return None
        with torch.inference_mode():
            pairs = [(as_numpy(quantized(*x)), as_numpy(module(*x))) for x in sets]
        if mean:
            return float(np.mean(np.concatenate([np.abs(a - b).ravel() for q, f in pairs for a, b in zip(q, f)])))
        return max(max_abs_diff(q, f) for q, f in pairs)

    with torch.inference_mode():
        lat_q = latency_ms(lambda: quantized(*graph.example), decisions)
        lat_f = latency_ms(lambda: module(*graph.example), decisions)
    path = out_dir / f"{graph.name}_int8.pt"
    try:
        save_torchscript(quantized, graph.example, path)
        saved = path.name
    except Exception as exc:  # noqa: BLE001  (the int8 module is still measured; the file is optional)
        saved = f"not saved ({type(exc).__name__}: {exc})"
    return {
        "method": ("torch.ao.quantization.quantize_dynamic, nn.Linear -> qint8, per-channel weight scales "
                   "(activations quantised per call)"),
        "quantized_part": quantized_part,
        "torchscript": saved,
        "onnx": None,
        "onnx_note": "torch's ONNX exporter has no dynamic-int8 Linear; the float ONNX file is the deployable one",
        "max_abs_diff_vs_float": {"random": diff(graph.random_inputs), "real": diff(graph.real_inputs)},
        "mean_abs_diff_vs_float": {"random": diff(graph.random_inputs, True), "real": diff(graph.real_inputs, True)},
        "latency": {"pytorch_float32": lat_f, "pytorch_int8": lat_q},
        "state_dict_bytes": {"float32": state_dict_bytes(module), "int8": state_dict_bytes(quantized)},
        "success_rate_change": None,
        "success_rate_note": SUCCESS_NOTE,
    }
