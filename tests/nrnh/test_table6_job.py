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


def _arenas_job(overrides: list[str]) -> dict:
    from tests.conftest import compose_cfg

    return OmegaConf.to_container(compose_cfg(["+experiment=nrnh_arenas", *overrides]), resolve=True)["nrnh_table6"]


def test_the_arenas_preset_transfers_the_arena_a_agent_and_checks_its_names(tmp_path):
    job = _arenas_job([])
    _check(job)
    assert job["arenas"]["c"]["methods"] == ["NRNH-AR-a", "DQN", "DDPG", "TD3", "SAC"]
    run_dir = tmp_path / "runs" / "arena_b_NRNH-AR-a_s2"
    args = run_overrides(job, "NRNH-AR-a", "car_static_b", 2, run_dir, None, "none")
    assert f"init_from={(tmp_path / 'runs' / 'table6_NRNH-AR_s2').resolve()}" in args
    assert "pipeline.phases=[drl]" in args and "env=car_static_b" in args
    assert not any(a.startswith("init_from=") for a in run_overrides(job, "DQN", "car_static_b", 2, run_dir, None,
                                                                      "none"))
    job["methods"]["NRNH-AR-a"]["init_from"] = "SAC"
    with pytest.raises(ConfigError, match=r"methods.NRNH-AR-a.init_from='SAC' is not a method run in the base arena; "
                                          r"allowed: \['NRNH-AR'\]"):
        _check(job)
    job = _arenas_job(["nrnh_table6.path_figure.arena=d"])
    with pytest.raises(ConfigError, match=r"path_figure names arena 'd' / method 'NRNH-AR-a', which the job does not"):
        _check(job)
    job = _arenas_job(["nrnh_table6.path_figure.method=DQN"])
    with pytest.raises(ConfigError, match=r"path_figure.method='DQN' trains algo='dqn'; the path is drawn for a "
                                          r"tri-fold agent: allowed: a method with algo nrnh"):
        _check(job)


def test_the_arenas_job_runs_transfer_and_baselines_and_draws_the_path(tmp_path):
    """Real tiny runs: NRNH-AR in (a), then NRNH-AR-a (from it) and DQN in (c); Table 6's columns per arena."""
    import json

    from nrnh_torchrl.nrnh.table6 import nrnh_table6_job
    from tests.conftest import compose_cfg

    tiny = ["pipeline.ssl.budget.steps=15", "pipeline.usl.budget.steps=15", "pipeline.phase_eval_episodes=2",
            "algo.hidden_sizes=[16,16]", "env.params.max_steps=8"]
    cfg = compose_cfg(["+experiment=nrnh_arenas", "logger=none", "pipeline.perception.cnn2_in_loop=false",
                       "nrnh_table6.seeds=[1]", "nrnh_table6.drl_episodes=2", "nrnh_table6.eval_episodes=2",
                       "nrnh_table6.arenas={c: {env: car_static_c, methods: [NRNH-AR-a, DQN]}}",
                       f"nrnh_table6.extra_overrides={json.dumps(tiny)}", f"nrnh_table6.output_dir={tmp_path}",
                       "nrnh_table6.algo_overrides.dqn.hidden_sizes=[16,16]",
                       "nrnh_table6.algo_overrides.nrnh.batch_size=4"])
    report = nrnh_table6_job(cfg)
    transfer = json.loads((tmp_path / "runs" / "arena_c_NRNH-AR-a_s1" / "summary.json").read_text())
    assert transfer["env"] == "car_static_c" and transfer["phases"] == ["drl"]
    assert transfer["init_from"].startswith(str((tmp_path / "runs" / "table6_NRNH-AR_s1").resolve()))
    assert [r["method"] for r in report["arenas"]["c"]["rows"]] == ["NRNH-AR-a", "DQN"]
    md = (tmp_path / "table6.md").read_text()
    assert "## Arena (c): `car_static_c`" in md and "| NRNH-AR-a |" in md.split("## Arena (c)")[1]
    path = json.loads((tmp_path / "fig8_path_c.json").read_text())
    assert path["layout"] == "car_static_c" and len(path["poses"]) == path["steps"] + 1 == len(path["actions"]) + 1
    assert (tmp_path / "fig8_path_c.png").is_file()
