"""The car's macro actions (forward, turn left, turn right, back) and the continuous → macro mapping.

Each macro action is a short timed sequence of (speed, steering) segments, the shape of the published code:
``forward`` drives straight for ``forward_s``; ``back`` reverses straight for ``back_s``; ``left`` / ``right`` are
three-point turns, ``turn_repeats`` × [reverse steering away, forward steering towards], each segment
``turn_segment_s`` long at ``turn_steer`` × full lock. Both halves of a pair rotate the car the same way, so a turn
pivots the car roughly on the spot (the defaults give ≈ 90°, see :func:`turn_angle`).

Continuous mode (for DDPG / TD3 / SAC, whose actors output one number, as the paper's actor does): a ∈ [-1, 1] is
cut into ``n`` equal bins, bin k → the k-th configured action; with the default order, [-1, -0.5) → forward,
[-0.5, 0) → left, [0, 0.5) → right, [0.5, 1] → back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from envs.sim.car_kinematics import CarGeometry, Segment

ACTION_NAMES = ("forward", "left", "right", "back")


@dataclass(frozen=True)
class MacroTiming:
    """Speeds (m/s) and durations (s) of the macro actions."""

    speed: float = 0.25
    forward_s: float = 1.0
    back_s: float = 0.5
    turn_segment_s: float = 0.29
    turn_repeats: int = 3
    turn_steer: float = 1.0


def macro_segments(name: str, timing: MacroTiming) -> tuple[Segment, ...]:
    """The segments of the macro action ``name``; ValueError naming the allowed names otherwise."""
    v, t = timing.speed, timing.turn_segment_s
    if name == "forward":
        return (Segment(v, 0.0, timing.forward_s),)
    if name == "back":
        return (Segment(-v, 0.0, timing.back_s),)
    if name in ("left", "right"):
        s = timing.turn_steer if name == "left" else -timing.turn_steer
        return (Segment(-v, -s, t), Segment(v, s, t)) * timing.turn_repeats
    raise ValueError(f"action name {name!r} is not known; allowed: {', '.join(ACTION_NAMES)}")


def turn_angle(timing: MacroTiming, geometry: CarGeometry) -> float:
    """Heading change (rad, + = left) of a full ``left`` macro action without obstacles."""
    return sum(seg.speed * seg.duration * geometry.curvature(seg.steer) for seg in macro_segments("left", timing))


def continuous_to_index(value: float, n: int) -> int:
    """Bin of ``value`` ∈ [-1, 1] among ``n`` equal bins (1.0 falls in the last bin)."""
    if not math.isfinite(value):
        raise ValueError(f"action {value!r} is not finite; allowed: a number in [-1, 1]")
    return min(int((value + 1.0) * 0.5 * n), n - 1) if value > -1.0 else 0
