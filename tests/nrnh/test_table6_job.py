"""The Table-6 job's config checks: methods to run and extra envs."""

import pytest
from omegaconf import OmegaConf

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.nrnh.table6 import _check, run_overrides
from tests.conftest import CONF


def _job() -> dict:
    return OmegaConf.to_container(OmegaConf.load(CONF / "experiment" / "nrnh_table6.yaml"))["nrnh_table6"]


def test_run_methods_must_name_methods_and_extra_envs_may_be_null():
    job = _job()
    job["run_methods"], job["extra_envs"] = ["NRNH-AR"], None
    _check(job)
    job["run_methods"] = ["NRNH"]
    with pytest.raises(ConfigError, match=r"run_methods names unknown methods \['NRNH'\]; allowed: \['DQN'"):
        _check(job)


def test_a_methods_own_overrides_reach_its_command(tmp_path):
    args = run_overrides(_job(), "NRNH-AR-eq12", "car_static_a", 2, tmp_path, None, "none")
    assert "algo.imitation_weight=0.0" in args and "seed=2" in args
    assert "pipeline.perception.cnn2_in_loop=false" in args


def _fake_run(run_dir, phases: list[str], successes: list[bool]) -> None:
    """The two files the report reads from a finished tri-fold run."""
    import json

    run_dir.mkdir(parents=True)
    phase_results = [{"name": p, "converged_at_step": 10 if p == "usl" else None, "steps": 40, "cpu_util": 0.9,
                      "oscillation": 0.01 * (i + 1), "reaction_delay_ms": 6.5} for i, p in enumerate(phases)]
    summary = {"eval": {"success_rate": 0.9, "n": 10, "mean_return": 7.5}, "wall_time_s": 60.0,
               "phase_results": phase_results}
    curves = {"drl": {"episode_success": successes, "episode_returns": [float(s) for s in successes]}}
    (run_dir / "summary.json").write_text(json.dumps(summary))
    (run_dir / "phase_curves.json").write_text(json.dumps(curves))


def test_the_phase_order_preset_runs_each_order_and_reports_table4_for_each(tmp_path):
    from nrnh_torchrl.nrnh.table6_report import write_report
    from tests.conftest import compose_cfg

    job = OmegaConf.to_container(compose_cfg(["+experiment=nrnh_phase_order"]), resolve=True)["nrnh_table6"]
    _check(job)
    orders = {m: job["methods"][m]["phases"] for m in job["run_methods"]}
    assert orders == {"NRNH-AR": ["ssl", "usl", "drl"], "USL-SSL-DRL": ["usl", "ssl", "drl"],
                      "SSL-DRL": ["ssl", "drl"], "USL-DRL": ["usl", "drl"], "DRL": ["drl"]}
    assert "pipeline.phases=[usl,ssl,drl]" in run_overrides(job, "USL-SSL-DRL", "car_static_a", 1, tmp_path, None,
                                                           "none")
    runs = []
    for method in ("USL-SSL-DRL", "DRL"):
        _fake_run(tmp_path / "runs" / f"table6_{method}_s1", orders[method], [False] * 5 + [True] * 20)
        runs.append((method, "car_static_a", 1, "table6"))
    report = write_report(tmp_path, job, runs, {}, 1.0, None)
    md = (tmp_path / "table6.md").read_text()
    assert md.startswith("# NRNH-AR phase orders")
    assert "## Table 4 (USL-SSL-DRL, mean over seeds)" in md and "## Table 4 (DRL, mean over seeds)" in md
    assert "## Table 4 (NRNH-AR" not in md  # not run: no section
    section = md.split("## Table 4 (USL-SSL-DRL")[1].split("## Table 4 (DRL")[0]
    assert "| usl | 10 | 1/1 |" in section and "| ssl | 40 | 0/1 |" in section
    assert [r["method"] for r in report["rows"]] == ["USL-SSL-DRL", "DRL"]
    assert [r["episodes_to_reach"] for r in report["rows"]] == [[23], [23]]  # 20-episode window at 90 %
    assert (tmp_path / "phase_order.png").is_file()
