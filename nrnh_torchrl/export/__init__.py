"""Deployable policy export: the on-robot decision path as TorchScript + ONNX files and a measured report.

``python -m nrnh_torchrl.export checkpoint=<path>``; from Python, :func:`export_policy` (SphereNav / off-policy
checkpoints) and :func:`export_car` (CNN2 → actor, any actor module). Submodules: ``policy`` / ``car`` (what is
exported), ``formats`` (files, checks), ``measure`` (size, memory, latency), ``quantize`` (optional int8 actor).
"""

from nrnh_torchrl.export.car import CarDecision, car_actor, load_actor
from nrnh_torchrl.export.policy import DeployedPolicy, load_policy
from nrnh_torchrl.export.quantize import quantized_actor
from nrnh_torchrl.export.run import REPORT, ExportCheckError, export_car, export_policy

__all__ = ["REPORT", "CarDecision", "DeployedPolicy", "ExportCheckError", "car_actor", "export_car", "export_policy",
           "load_actor", "load_policy", "quantized_actor"]
