"""How far a trained agent's success holds up along one perturbation axis (``evaluate.py suite=robustness``).

The reference is the success rate at strength 0 (the unperturbed robot). For each ``fraction`` f (0.9 and 0.5 by
default) the axis reports the first swept strength, walking up from 0, whose success rate falls below f times the
reference: the strength at which the agent keeps less than 90 % (or 50 %) of its unperturbed success. None means it
never falls below within the swept range.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from nrnh_torchrl.evaluation.stress_regions import axis_series

DEFAULT_FRACTIONS = (0.9, 0.5)


def falls_below(strengths: Sequence[float], success: Sequence[float], fraction: float) -> float | None:
    """The first strength (sorted ascending, the first one the reference) with success < fraction × reference."""
    if len(strengths) != len(success) or not strengths:
        raise ValueError(f"need one success rate per strength, got {len(strengths)} strengths and {len(success)} rates")
    order = sorted(range(len(strengths)), key=lambda i: strengths[i])
    reference = success[order[0]]
    for i in order[1:]:
        if success[i] < fraction * reference:
            return float(strengths[i])
    return None


def robustness_summary(result: Mapping) -> list[dict]:
    """Per axis: the swept strengths, the unperturbed success and where it falls below each fraction of it."""
    settings = result["settings"]
    fractions = tuple((settings.get("robustness") or {}).get("fractions", DEFAULT_FRACTIONS))
    out = []
    for axis, spec in settings["axes"].items():
        values, srs = axis_series(result["configurations"], axis)
        if not values:
            continue
        out.append({"axis": axis, "label": spec.get("label", axis), "unit": spec.get("unit", ""),
                    "strengths": values, "success": srs, "reference": srs[0],
                    "falls_below": {f: falls_below(values, srs, f) for f in fractions}})
    return out

