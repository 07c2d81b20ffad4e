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

import torch
from torch import nn

from nrnh_torchrl.export.formats import Graph, as_numpy, save_torchscript
from nrnh_torchrl.export.measure import latency_ms, max_abs_diff

SUCCESS_NOTE = ("not measured by the export: evaluate the quantized actor on the car task (evaluate.py) and fill "
                "in the success-rate change")


def quantized_actor(module: nn.Module) -> nn.Module:
    """A copy of ``module`` with every ``nn.Linear`` dynamically quantised to int8 (the original is untouched)."""
    from torch.ao.quantization import quantize_dynamic

    with warnings.catch_warnings():  # torch.ao's deprecation notice; it still is torch's dynamic quantiser
        warnings.simplefilter("ignore")
        return quantize_dynamic(copy.deepcopy(module).eval(), {nn.Linear}, dtype=torch.qint8)


def state_dict_bytes(module: nn.Module) -> int:
    """Serialized size of the module's state dict (counts int8 packed weights, which ``parameters()`` hides)."""
    buf = io.BytesIO()
    torch.save(module.state_dict(), buf)
    return buf.getbuffer().nbytes


def quantization_report(graph: Graph, quantized: nn.Module, out_dir: Path, decisions: int,
                        quantized_part: str) -> dict:
    """int8 vs float32 on the graph's inputs: output difference, latency, state-dict bytes; saves TorchScript."""
    module = graph.module.eval()

    def diff(sets: list[tuple[torch.Tensor, ...]]) -> float | None:
        if not sets:
            return None
        with torch.inference_mode():
            return max(max_abs_diff(as_numpy(quantized(*x)), as_numpy(module(*x))) for x in sets)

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
        "method": "torch.ao.quantization.quantize_dynamic, nn.Linear -> qint8 (weights int8, activations per call)",
        "quantized_part": quantized_part,
        "torchscript": saved,
        "onnx": None,
        "onnx_note": "torch's ONNX exporter has no dynamic-int8 Linear; the float ONNX file is the deployable one",
        "max_abs_diff_vs_float": {"random": diff(graph.random_inputs), "real": diff(graph.real_inputs)},
        "latency": {"pytorch_float32": lat_f, "pytorch_int8": lat_q},
        "state_dict_bytes": {"float32": state_dict_bytes(module), "int8": state_dict_bytes(quantized)},
        "success_rate_change": None,
        "success_rate_note": SUCCESS_NOTE,
    }
