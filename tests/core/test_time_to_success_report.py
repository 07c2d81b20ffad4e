"""The time-to-success benchmark's result files (benchmarks/time_to_success.py): kept runs, censoring, reports."""

import importlib.util
import json
import sys
from pathlib import Path

import pytest

_ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("bench_time_to_success", _ROOT / "benchmarks" / "time_to_success.py")
bench = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = bench  # dataclasses resolve their module's annotations through it
_spec.loader.exec_module(bench)

SETTINGS = {"preset": "stage1_best", "target": 0.9, "every": 100, "episodes": 5, "max_frames": 300,
            "sb3_schedule": "interleaved"}


def test_the_first_evaluation_at_the_target_ends_the_race_and_a_miss_is_censored():
    marks = [(100, 10.0, 0.4), (200, 21.0, 0.9), (300, 33.0, 1.0)]
    hit = bench.first_hit("ours", 1, marks, 0.9, 300, 33.0)
    assert (hit.frames, hit.seconds, hit.success_rate, hit.reached) == (200, 21.0, 0.9, True)
    miss = bench.first_hit("sb3", 1, marks[:1], 0.9, 300, 40.0)
    assert (miss.frames, miss.seconds, miss.reached) == (300, 40.0, False) and miss.cell().startswith(">40 s")


def test_runs_kept_apart_report_together(tmp_path, capsys):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    bench.save(bench.first_hit("ours", 1, [(100, 10.0, 0.95)], 0.9, 100, 10.0), a, SETTINGS)
    bench.save(bench.first_hit("sb3", 1, [(100, 12.0, 0.5), (200, 40.0, 0.92)], 0.9, 200, 40.0), b, SETTINGS)
    results, target = bench.load([a, b])
    assert target == 0.9 and [(r.contestant, r.frames, r.seconds) for r in results] == [("ours", 100, 10.0),
                                                                                     ("sb3", 200, 40.0)]
    bench.report(results, target)
    out = capsys.readouterr().out
    assert "| 1 | 10 s (100 frames, SR 0.95) | 40 s (200 frames, SR 0.92) | 0.25 |" in out
    assert "| 200 |  | 0.92 (40 s) |" in out  # the evaluation curve of each run


@pytest.mark.parametrize("change", [{"target": 0.8}, {"sb3_schedule": "batched"}])
def test_files_of_different_settings_are_refused(tmp_path, change):
    a, b = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    run = bench.first_hit("ours", 1, [(100, 10.0, 0.95)], 0.9, 100, 10.0)
    bench.save(run, a, SETTINGS)
    bench.save(run, b, {**SETTINGS, **change})
    with pytest.raises(SystemExit, match="mix settings"):
        bench.load([a, b])


def test_the_kept_race_reports_from_its_file():
    kept = _ROOT / "docs" / "performance_runs" / "time_to_success.jsonl"
    results, target = bench.load([kept])
    assert target == 0.9 and sorted((r.contestant, r.seed) for r in results) == [
        (c, s) for c in ("ours", "sb3") for s in (1, 2, 3)]
    for r in results:
        line = next(json.loads(x) for x in kept.read_text().splitlines() if json.loads(x)["contestant"] == r.contestant
                    and json.loads(x)["seed"] == r.seed)
        assert r.reached == (max(m[2] for m in line["marks"]) >= target)
