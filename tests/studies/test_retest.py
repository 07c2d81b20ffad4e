"""The fresh re-test of kept checkpoints (nrnh_torchrl/studies/retest.py) over a real tiny run."""

import csv
import json
import shutil

import pytest

from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.studies.retest import main, retest_report, select
from tests.conftest import TINY, compose_cfg

SHORT = ["env_params={max_steps:30}"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """One SAC run with checkpoints and in-training evaluations at 100, 200 and 300 frames."""
    root = tmp_path_factory.mktemp("retest")
    run(compose_cfg([*TINY, "logger=none", "algo.fast_losses=false", "algo.batch_size=32", "eval.every_frames=100",
                     "train.keep_checkpoints=10", "env.params.max_steps=30"]), run_dir=root / "a")
    return root


def _with_history(root, tmp_path, rates):
    """A copy of the run whose in-training SRs are ``rates`` (so the selection is known)."""
    copy = tmp_path / "copy"
    shutil.copytree(root, copy)
    path = copy / "a" / "summary.json"
    summary = json.loads(path.read_text())
    assert [e["frames"] for e in summary["eval_history"]] == [100, 200, 300]
    for entry, rate in zip(summary["eval_history"], rates):
        entry["success_rate"] = rate
    path.write_text(json.dumps(summary))
    return copy


def test_every_evaluated_checkpoint_is_retested_and_the_selection_is_marked(runs, tmp_path):
    root = _with_history(runs, tmp_path, [0.2, 0.9, 0.5])
    paths = retest_report(root, episodes=3, workers=1, extra=SHORT)
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert [int(r["frames"]) for r in rows] == [100, 200, 300]
    assert [r["selected"] for r in rows] == ["False", "True", "False"]
    assert [r["final"] for r in rows] == ["False", "False", "True"]
    assert [float(r["train_success_rate"]) for r in rows] == [0.2, 0.9, 0.5]
    for r in rows:
        assert int(r["n"]) == 3
        k = round(float(r["success_rate"]) * 3)
        assert (float(r["success_lo"]), float(r["success_hi"])) == pytest.approx(wilson_interval(k, 3))
    chosen = rows[1]
    k = round(float(chosen["success_rate"]) * 3)
    lo, hi = wilson_interval(k, 3)
    md = paths["markdown"].read_text()
    assert f"selected by the in-training evaluations (1 runs): fresh {k}/3 = {k / 3:.3f} [{lo:.3f}, {hi:.3f}]" in md
    assert "their in-training SR, mean 0.900" in md
    # the suite results are kept per checkpoint and reused by a later call
    results = root / "a" / "eval" / "retest" / "200" / "results.json"
    stamp = results.stat().st_mtime_ns
    retest_report(root, episodes=3, workers=1, extra=SHORT)
    assert results.stat().st_mtime_ns == stamp
    assert json.loads(results.read_text())["episodes"] == 3
    # other actions or other env params are another evaluation: never answered from the kept results
    paths = retest_report(root, episodes=3, workers=1, extra=[*SHORT, "action_selection.kind=critic"])
    assert json.loads(results.read_text())["action_selection"]["kind"] == "critic"
    assert "critic-guided deterministic actions" in paths["markdown"].read_text()
    retest_report(root, episodes=3, workers=1, extra=["env_params={max_steps:20}", "action_selection.kind=critic"])
    assert json.loads(results.read_text())["env_params"] == {"max_steps": 20}


def test_ties_go_to_the_later_checkpoint():
    rows = [{"frames": f, "train_success_rate": sr} for f, sr in ((100, 0.9), (200, 0.9), (300, 0.8))]
    assert select(rows)["frames"] == 200


def test_checkpoints_without_an_evaluation_are_skipped_and_bad_input_fails_clearly(runs, tmp_path, capsys):
    root = _with_history(runs, tmp_path, [0.1, 0.2, 0.3])
    summary_path = root / "a" / "summary.json"
    summary = json.loads(summary_path.read_text())
    summary["eval_history"] = summary["eval_history"][1:]  # no in-training evaluation at 100 frames
    summary_path.write_text(json.dumps(summary))
    with open(retest_report(root, episodes=2, workers=1, extra=SHORT)["csv"]) as fh:
        assert [int(r["frames"]) for r in csv.DictReader(fh)] == [200, 300]
    (tmp_path / "empty").mkdir()
    assert main([str(tmp_path / "empty")]) == 2
    assert "no finished run with kept, evaluated checkpoints" in capsys.readouterr().err
    assert main([str(root), "--episodes", "0"]) == 2
    assert "episodes=0 is invalid; allowed: an integer >= 1" in capsys.readouterr().err
