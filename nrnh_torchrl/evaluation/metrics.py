"""Episode outcomes and their aggregates. Binary rates carry 95 % Wilson score intervals (thesis §3.5.4,
:mod:`envs.sim.wilson`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from envs.sim.wilson import Z95, wilson_interval

__all__ = ["Z95", "Episode", "outcome_of", "pooled_successes", "summarize", "wilson_interval"]


def pooled_successes(rows: Sequence[Mapping], rate: str = "success_rate") -> tuple[int, int, float, float]:
    """Successes and episodes summed over result rows (each with ``rate`` and ``n``), and their Wilson interval."""
    k = sum(round(r[rate] * r["n"]) for r in rows)
    n = sum(int(r["n"]) for r in rows)
    return (k, n, *wilson_interval(k, n))


@dataclass(frozen=True)
class Episode:
    """One finished episode. ``outcome`` is success, collision or timeout (neither of the first two)."""

    ret: float
    length: int
    outcome: str
    terms: dict[str, float] | None = None


def outcome_of(success: bool, collision: bool) -> str:
    return "success" if success else ("collision" if collision else "timeout")


def summarize(episodes: Sequence[Episode]) -> dict:
    """n, rates with Wilson intervals, mean/std return and mean length; per-term means when present."""
    n = len(episodes)
    out: dict = {"n": n}
    for name in ("success", "collision", "timeout"):
        k = sum(e.outcome == name for e in episodes)
        out[f"{name}_rate"] = k / n if n else 0.0
        out[f"{name}_ci"] = list(wilson_interval(k, n))
    rets = [e.ret for e in episodes]
    mean = sum(rets) / n if n else 0.0
    out["mean_return"] = mean
    out["std_return"] = math.sqrt(sum((r - mean) ** 2 for r in rets) / n) if n else 0.0
    out["mean_length"] = sum(e.length for e in episodes) / n if n else 0.0
    if n and episodes[0].terms:
        out["mean_reward_terms"] = {k: sum(e.terms[k] for e in episodes) / n for k in episodes[0].terms}
    return out

