"""``evaluate.py suite=robustness_car`` on the shipped car agent: CNN2 in the loop, one set of episodes for all."""

from __future__ import annotations

import json

from tests.conftest import run_script_subprocess


def test_the_car_robustness_suite_runs_on_the_shipped_agent(tmp_path):
    out = tmp_path / "run"
    proc = run_script_subprocess("evaluate.py", [
        "suite=robustness_car", "checkpoint=zoo:car_trifold_s1", "episodes=2", "only=[RC-SN-0.00,RC-IN-80,RC-AD-1]",
        f"hydra.run.dir={out}"], tmp_path, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads((out / "results.json").read_text())
    rows = {r["id"]: r for r in result["configurations"]}
    assert set(rows) == {"RC-SN-0.00", "RC-IN-80", "RC-AD-1"} and result["cnn2_in_loop"] is True
    assert len({r["seed"] for r in rows.values()}) == 1  # the same episodes under each perturbation
    assert all(r["n"] == 2 and len(r["outcomes"]) == 2 for r in rows.values())
    report = (out / "report.md").read_text()
    assert "## Robustness by perturbation axis" in report and "Ultrasonic noise σ" in report
    assert (out / "plots" / "stress_axes.png").is_file()


def test_a_sphere_perturbation_on_the_car_is_one_line(tmp_path):
    proc = run_script_subprocess("evaluate.py", [
        "suite=robustness", "checkpoint=zoo:car_trifold_s1", "episodes=1", "only=[RB-LN-0.20]",
        f"hydra.run.dir={tmp_path / 'run'}"], tmp_path, timeout=600)
    assert proc.returncode == 2
    last = proc.stderr.strip().splitlines()[-1]
    assert "do not apply to the CarSearch env" in last and "allowed: sonar_noise_m" in last
