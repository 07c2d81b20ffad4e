"""Aggregation of a (fake) Hydra multirun over seeds: grouping by setting, mean/IQM with bootstrap, Wilson per seed."""

import csv
import json

import pytest
import yaml

from nrnh_torchrl.evaluation import aggregate as agg
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.evaluation.stats import bootstrap_ci, iqm

# (overrides, seed, successes out of 50)
RUNS = [
    (["reward.terms.safety.weight=0"], 1, 20),
    (["reward.terms.safety.weight=0"], 2, 30),
    (["reward.terms.safety.weight=0"], 3, 25),
    (["reward.terms.safety.weight=1"], 1, 45),
    (["reward.terms.safety.weight=1"], 2, 48),
    (["reward.terms.safety.weight=1"], 3, 10),
    (["reward.terms.safety.weight=1"], 4, 47),
]


def fake_multirun(root, runs=RUNS, n=50):
    for i, (overrides, seed, k) in enumerate(runs):
        run = root / f"{i}_spherenav_sac_s{seed}"
        (run / ".hydra").mkdir(parents=True)
        # seed sits between other overrides, as Hydra writes them
        (run / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump([overrides[0], f"seed={seed}", "logger=none"]))
        ev = {"n": n, "success_rate": k / n, "collision_rate": (n - k) / n, "timeout_rate": 0.0,
              "mean_return": 10.0 * k, "success_ci": list(wilson_interval(k, n))}
        (run / "summary.json").write_text(json.dumps({"seed": seed, "frames": 1000, "eval": ev}))
    return root


def test_groups_by_setting_ignoring_seed(tmp_path):
    runs, incomplete = agg.find_runs(fake_multirun(tmp_path))
    groups = agg.group_runs(runs)
    assert list(groups) == ["reward.terms.safety.weight=0, logger=none", "reward.terms.safety.weight=1, logger=none"]
    assert [r.seed for r in groups["reward.terms.safety.weight=1, logger=none"]] == [1, 2, 3, 4]
    assert incomplete == []
    assert agg.setting_of(["+seed=3", "algo=td3"]) == "algo=td3" and agg.setting_of(["seed=1"]) == "(no overrides)"


def test_tables_have_mean_iqm_bootstrap_and_wilson(tmp_path):
    root = fake_multirun(tmp_path / "multirun")
    # a run that crashed before writing its summary
    (root / "9_crashed" / ".hydra").mkdir(parents=True)
    (root / "9_crashed" / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump(["seed=9"]))
    paths = agg.aggregate(root, resamples=2000)
    with open(paths["csv"]) as fh:
        rows = {r["setting"]: r for r in csv.DictReader(fh)}
    w1 = rows["reward.terms.safety.weight=1, logger=none"]
    srs = [0.90, 0.96, 0.20, 0.94]
    assert int(w1["seeds"]) == 4
    assert float(w1["success_mean"]) == pytest.approx(sum(srs) / 4)
    assert float(w1["success_iqm"]) == pytest.approx(iqm(srs)) == pytest.approx((0.90 + 0.94) / 2)
    lo, hi = bootstrap_ci(srs, resamples=2000)
    assert (float(w1["success_mean_lo"]), float(w1["success_mean_hi"])) == pytest.approx((lo, hi))
    assert float(w1["success_mean_lo"]) <= float(w1["success_mean"]) <= float(w1["success_mean_hi"])
    # the IQM ignores the one bad seed, the mean does not
    assert float(w1["success_iqm"]) > float(w1["success_mean"])
    with open(paths["seeds_csv"]) as fh:
        seeds = list(csv.DictReader(fh))
    assert len(seeds) == 7
    s = next(r for r in seeds if r["setting"].startswith("reward.terms.safety.weight=0") and r["seed"] == "2")
    assert (float(s["success_lo"]), float(s["success_hi"])) == pytest.approx(wilson_interval(30, 50))
    # the markdown names each setting by what varies and lists the sweep's shared overrides once
    assert rows["reward.terms.safety.weight=0, logger=none"]["varied"] == "reward.terms.safety.weight=0"
    md = paths["markdown"].read_text()
    assert "Common to every run: `logger=none`" in md
    assert "## reward.terms.safety.weight=0\n" in md and "95% Wilson" in md and "9_crashed" in md
    assert float(w1["return_mean"]) == pytest.approx(10.0 * (45 + 48 + 10 + 47) / 4)
    assert md.count("| **mean** |") == 2


def test_cli_and_errors(tmp_path, capsys):
    assert agg.main([str(fake_multirun(tmp_path / "m")), "--out", str(tmp_path / "out"), "--resamples", "200"]) == 0
    assert (tmp_path / "out" / "aggregate.md").is_file()
    assert agg.main([str(tmp_path / "missing")]) == 2
    assert "error: multirun dir" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert agg.main([str(tmp_path / "empty")]) == 2
    assert "no finished runs below" in capsys.readouterr().err


def test_the_markdown_holds_each_runs_learning_curve(tmp_path):
    root = fake_multirun(tmp_path / "multirun", runs=RUNS[:1] + RUNS[3:4])
    for run, history in zip(sorted(root.iterdir()), ([(500, 0.1), (1000, 0.4)], [(500, 0.3), (1000, 0.9)]),
                            strict=True):
        summary = json.loads((run / "summary.json").read_text())
        summary["eval_history"] = [{"frames": f, "success_rate": sr, "n": 50} for f, sr in history]
        summary["wall_time_s"] = 12.0
        (run / "summary.json").write_text(json.dumps(summary))
    md = agg.aggregate(root, resamples=200)["markdown"].read_text()
    curves = md[md.index("## Learning curves"):]
    assert ("| Frames | reward.terms.safety.weight=0, seed 1 | reward.terms.safety.weight=1, seed 1 |"
            in curves)
    assert "| 500 | 0.100 | 0.300 |" in curves and "| 1000 | 0.400 | 0.900 |" in curves
    assert "| 1 | 50 | 0.400 |" in md and "| 12 |" in md  # the seed rows carry the wall time


def test_runs_without_an_evaluation_history_print_no_curves(tmp_path):
    md = agg.aggregate(fake_multirun(tmp_path / "multirun"), resamples=200)["markdown"].read_text()
    assert "## Learning curves" not in md
