"""search.py: an Optuna study of training runs that checks its space first, resumes, and survives a killed worker."""

from __future__ import annotations

import csv
import json
import shutil

import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.search_space import parse_param, parse_space
from nrnh_torchrl.core.study import Study
from tests.conftest import TINY, compose_cfg, run_script_subprocess

BASE = [*TINY, "env=spherenav_stage1", "reward=spherenav_curriculum", "env.params.max_steps=60",
        "train.total_frames=200", "train.checkpoint_every_frames=100", "eval.every_frames=1000"]


def _search(**changes) -> dict:
    search = {"name": "tiny", "base": BASE, "objective": "eval.mean_return", "direction": None, "trials": 2,
              "seeds": [1], "sampler": "random", "seed": 0, "worker": 0,
              "space": {"algo.actor_lr": {"type": "float", "low": 1e-4, "high": 1e-3, "log": True},
                        "algo.hidden_sizes": {"type": "categorical", "choices": ["[16,16]", "[32,32]"]}}}
    return search | changes


def _study(tmp_path, **changes) -> Study:
    return Study(_search(**changes), compose_cfg, tmp_path / "study")


@pytest.mark.timeout(300)
def test_a_two_trial_study_runs_writes_its_results_and_resumes(tmp_path):
    best = _study(tmp_path).run()
    study_dir = tmp_path / "study"
    rows = list(csv.DictReader((study_dir / "trials.csv").open()))
    assert [r["state"] for r in rows] == ["COMPLETE", "COMPLETE"]
    values = {}
    for r in rows:  # each trial's value is its run's final evaluation, as summary.json holds it
        summary = json.loads((study_dir / r["run_folder"] / "seed_1" / "summary.json").read_text())
        assert summary["frames"] == 200 and summary["seed"] == 1
        assert float(r["value"]) == pytest.approx(summary["eval"]["mean_return"])
        assert r["algo.hidden_sizes"] in ("[16,16]", "[32,32]") and 1e-4 <= float(r["algo.actor_lr"]) <= 1e-3
        values[r["run_folder"]] = float(r["value"])
    assert best["trials_complete"] == 2 and best["direction"] == "maximize"
    assert best["value"] == max(values.values())
    assert best["command"].startswith("python train.py ")
    assert f"algo.hidden_sizes={best['params']['algo.hidden_sizes']}" in best["command"]
    assert json.loads((study_dir / "best.json").read_text()) == best
    # asking for a third trial runs one more; the two finished ones are left alone
    stamp = (study_dir / "trial_0000" / "seed_1" / "summary.json").stat().st_mtime_ns
    again = _study(tmp_path, trials=3).run()
    assert again["trials_complete"] == 3
    assert (study_dir / "trial_0000" / "seed_1" / "summary.json").stat().st_mtime_ns == stamp

    # a worker killed in a trial leaves it RUNNING with its folder: the next worker queues it again in that folder,
    # where the finished seed is read back instead of trained
    import optuna

    storage = optuna.storages.JournalStorage(
        optuna.storages.journal.JournalFileBackend(str(study_dir / "journal.log")))
    study = optuna.load_study(study_name="tiny", storage=storage)
    stale = study.ask({"algo.actor_lr": optuna.distributions.FloatDistribution(1e-4, 1e-3, log=True),
                       "algo.hidden_sizes": optuna.distributions.CategoricalDistribution(["[16,16]", "[32,32]"])})
    stale.set_user_attr("run_folder", "trial_killed")
    shutil.copytree(study_dir / "trial_0001", study_dir / "trial_killed")
    (study_dir / "trial_killed" / "seed_1" / ".lock").write_text("")
    final = _study(tmp_path, trials=4).run()
    trials = optuna.load_study(study_name="tiny", storage=storage).get_trials()
    assert trials[stale.number].state.name == "FAIL"
    resumed = [t for t in trials if t.user_attrs.get("run_folder") == "trial_killed" and t.state.name == "COMPLETE"]
    assert len(resumed) == 1 and resumed[0].params == stale.params
    assert resumed[0].value == pytest.approx(values["trial_0001"])
    assert final["trials_complete"] == 4


@pytest.mark.parametrize(
    ("key", "spec", "message"),
    [
        ("algo.actor_lr", {"type": "uniform", "low": 0.1, "high": 1}, "type='uniform' is not known; allowed: float"),
        ("algo.actor_lr", {"type": "float", "low": 1.0, "high": 0.1}, "low=1 > high=0.1; expected low <= high"),
        ("algo.actor_lr", {"type": "float", "low": 0.0, "high": 0.1, "log": True}, "low=0 is invalid with log: true"),
        ("algo.n_step", {"type": "int", "low": 1, "high": 3, "step": 0}, "step=0 is invalid"),
        ("algo.n_step", {"type": "int", "low": 1, "high": 2.5}, "are invalid for type: int"),
        ("algo.gamma", {"type": "categorical", "choices": []}, "choices=[] is invalid; expected a non-empty list"),
        ("algo.hidden_sizes", {"type": "categorical", "choices": [[64, 64]]}, "write a list value as its override"),
        ("algo.gamma", {"type": "float", "low": 0.9, "high": 0.99, "scale": 2}, "unknown field(s) ['scale']"),
    ],
)
def test_bad_space_entries_name_the_field(key, spec, message):
    with pytest.raises(ConfigError, match=f"search.space.{key}") as err:
        parse_param(key, spec)
    assert message in str(err.value)


def test_study_checks_keys_settings_and_trial_configs_before_any_run(tmp_path):
    with pytest.raises(ConfigError, match="search.space is empty"):
        parse_space({})
    space = _search()["space"] | {"algo.actor_rate": {"type": "float", "low": 0.1, "high": 1.0}}
    with pytest.raises(ConfigError, match=r"search.space key 'algo.actor_rate' is not a key of the training config "
                                          r"composed from .*; allowed here: .*algo.actor_lr"):
        _study(tmp_path, space=space)
    with pytest.raises(ConfigError, match="search.objective='eval.win_rate' is invalid; expected one of"):
        _study(tmp_path, objective="eval.win_rate")
    with pytest.raises(ConfigError, match="search.trials=0 is invalid"):
        _study(tmp_path, trials=0)
    # a range whose high end the training config refuses is caught at start-up, not in trial 17
    space = _search()["space"] | {"algo.batch_size": {"type": "int", "low": 32, "high": 10000}}
    with pytest.raises(ConfigError, match="algo.buffer_size=5000 is below algo.batch_size=10000"):
        _study(tmp_path, space=space)
    assert not (tmp_path / "study").exists()


@pytest.mark.timeout(120)
def test_search_cli_refuses_an_unknown_key_in_one_line(tmp_path):
    proc = run_script_subprocess("search.py", ["+search.space.algo.bogus={type:float,low:0.1,high:1.0}",
                                               f"search.study_dir={tmp_path / 'study'}"], tmp_path)
    assert proc.returncode == 2, proc.stderr[-2000:]
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("error: ")]
    assert len(lines) == 1 and "search.space key 'algo.bogus' is not a key of the training config" in lines[0]
    assert not (tmp_path / "study" / "journal.log").exists()
