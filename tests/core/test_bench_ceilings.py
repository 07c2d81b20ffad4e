"""The async benchmark's ceiling arithmetic (benchmarks/async_collection.py), on hand-computed numbers."""

import importlib.util
from pathlib import Path

import pytest

_PATH = Path(__file__).resolve().parents[2] / "benchmarks" / "async_collection.py"
_spec = importlib.util.spec_from_file_location("bench_async_collection", _PATH)
bench = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench)


def test_the_ceiling_is_the_frame_over_the_longer_of_updates_and_collection():
    # one process: 10 ms a frame, 6 of them in updates; async: 150 frames/s with 90 % in updates = 6 ms, no slowdown
    c = bench.ceilings(100.0, 0.6, 150.0, 0.9)
    assert c["ms_frame"] == pytest.approx(10.0) and c["ms_update"] == pytest.approx(6.0)
    assert c["slowdown"] == pytest.approx(1.0)
    assert c["overlap"] == pytest.approx(10.0 / 6.0) and c["with_slowdown"] == pytest.approx(10.0 / 6.0)
    # collection the longer part (4 of 10 ms in updates): the ceiling is set by the 6 ms of collection
    assert bench.ceilings(100.0, 0.4, 150.0, 0.6)["overlap"] == pytest.approx(10.0 / 6.0)
    # updates 20 % slower beside the collection process: 7.2 ms a frame, so at most 10 / 7.2
    slow = bench.ceilings(100.0, 0.6, 125.0, 0.9)
    assert slow["slowdown"] == pytest.approx(1.2) and slow["with_slowdown"] == pytest.approx(10.0 / 7.2)
