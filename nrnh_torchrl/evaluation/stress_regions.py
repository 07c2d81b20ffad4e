"""Stable region, cliff point and breakdown of one stress axis (the columns of thesis Table 18).

The thesis names them without a rule; ours: the reference is the success rate at the training value;
*stable* values keep SR >= reference − ``stable_drop`` without breaking down; the *cliff* is the first value
that is not stable, walking away from the training value (the nearest swept value) in each direction — none
when the training value itself breaks down; *breakdown* values have SR < ``breakdown_success``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence


def axis_series(rows: Sequence[Mapping], axis: str, key: str = "success_rate") -> tuple[list[float], list[float]]:
    """The swept values of one axis, ascending, and each configuration's ``key`` (empty lists if none ran)."""
    got = sorted((r["value"], r[key]) for r in rows if r["axis"] == axis)
    return [v for v, _ in got], [s for _, s in got]


def axis_regions(
    values: Sequence[float],
    success: Sequence[float],
    training_value: float,
    stable_drop: float = 0.05,
    breakdown_success: float = 0.5,
) -> dict[str, list[float]]:
    """``{"stable": [...], "cliff": [...], "breakdown": [...]}`` for an axis swept over sorted ``values``."""
    if len(values) != len(success) or not values:
        raise ValueError(f"need one success rate per value, got {len(values)} values and {len(success)} rates")
    ref_index = min(range(len(values)), key=lambda i: abs(values[i] - training_value))
    floor = success[ref_index] - stable_drop
    stable = [floor <= s and s >= breakdown_success for s in success]
    cliffs = []
    for direction in (-1, 1) if stable[ref_index] else ():  # no cliff where even the training value breaks down
        i = ref_index + direction
        while 0 <= i < len(values) and stable[i]:
            i += direction
        if 0 <= i < len(values):
            cliffs.append(values[i])
    return {
        "stable": [v for v, ok in zip(values, stable, strict=True) if ok],
        "cliff": sorted(cliffs),
        "breakdown": [v for v, s in zip(values, success, strict=True) if s < breakdown_success],
    }
