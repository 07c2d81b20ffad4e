"""``+experiment=ur3_table3`` on a tiny budget writes the Table 3 files beside the paper's rows."""

import json

from nrnh_torchrl.jobs import run_job
from nrnh_torchrl.ur3.solutions import best_solution
from tests.conftest import compose_cfg


def test_ur3_table3_job_writes_table_and_plot(tmp_path):
    cfg = compose_cfg([
        "+experiment=ur3_table3",
        "ur3_table3.seeds=[1]",
        "ur3_table3.episodes.q_learning=8",
        "ur3_table3.episodes.sarsa=8",
        "ur3_table3.episodes.dqn=2",
        "ur3_table3.episodes.deep_sarsa=2",
        "+ur3_table3.algo_overrides.dqn.hidden_sizes=[16,16]",
        "+ur3_table3.algo_overrides.deep_sarsa.hidden_sizes=[16,16]",
        f"ur3_table3.output_dir={tmp_path}",
        "train.init_random_frames=50",
        "logger=none",
    ])
    out = run_job(cfg)
    table = json.loads((tmp_path / "table3.json").read_text())
    assert [r["method"] for r in table["rows"]] == ["q_learning", "sarsa", "dqn", "deep_sarsa"]
    for row in table["rows"]:
        assert {"best_episode", "best_wall_s", "points", "delta_pct", "time_default_s", "time_bspline_s"} <= set(row)
        assert 1 <= row["best_episode"] <= row["episodes"] and 2 <= row["points"] <= 101
    assert table["rows"][0]["episodes"] == 8 and table["rows"][2]["frames"] == 200
    assert set(table["paper"]) == {"q_learning", "sarsa", "dqn", "deep_sarsa"}
    md = (tmp_path / "table3.md").read_text()
    assert "Q-Learning (paper) | 500 | (279; 04:55 h) | 63 | 2.98 %" in md and "Deep SARSA (ours, n=1)" in md
    assert (tmp_path / "paths_3d.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out["table_md"] == str(tmp_path / "table3.md")


def test_best_solution_prefers_smaller_error_then_fewer_points():
    def rec(ep, deltas, oob=False):
        return {"episode": ep, "wall_s": float(ep), "out_of_bounds": oob, "target": [0, 0, 0],
                "delta_pct": deltas, "path": [[i, 0, 0] for i in range(len(deltas))]}

    records = [rec(1, [100, 50, 30, 20, 25]), rec(2, [100, 40, 20]), rec(3, [100, 60, 1.0], oob=True)]
    best = best_solution(records)
    # episode 3's 1 % point lies outside A_search; episodes 1 and 2 tie on 20 %, episode 2 gets there in 3 points
    assert (best.episode, best.points, best.delta_pct) == (2, 3, 20.0)
    assert best.path.tolist() == [[0, 0, 0], [1, 0, 0], [2, 0, 0]]


def test_ur3_table3_job_run_again_into_its_folder_reuses_the_finished_runs(tmp_path):
    """A run folder belongs to one run: the job fills in what is missing instead of training over finished runs."""
    cfg = [
        "+experiment=ur3_table3", "ur3_table3.seeds=[1]", "ur3_table3.methods=[q_learning]",
        "ur3_table3.episodes.q_learning=8", f"ur3_table3.output_dir={tmp_path}", "logger=none",
    ]
    first = json.loads(json.dumps(run_job(compose_cfg(cfg))))
    summary = tmp_path / "runs" / "q_learning_s1" / "summary.json"
    stamp = summary.stat().st_mtime_ns
    second = run_job(compose_cfg(cfg))
    assert summary.stat().st_mtime_ns == stamp  # not trained again
    assert json.loads((tmp_path / "table3.json").read_text())["rows"][0]["episodes"] == 8
    assert second["table_md"] == first["table_md"]


def test_ur3_table3_over_random_targets_with_learning_curves(tmp_path):
    """``ur3_table3.target_seeds``: one run per seed and target, the mean's interval over them, and Figs. 5-6."""
    import csv

    cfg = [
        "+experiment=ur3_table3", "ur3_table3.seeds=[1]", "ur3_table3.methods=[q_learning,sarsa]",
        "ur3_table3.episodes.q_learning=12", "ur3_table3.episodes.sarsa=12", "ur3_table3.target_seeds=[0,3,4]",
        f"ur3_table3.output_dir={tmp_path}", "logger=none",
    ]
    out = run_job(compose_cfg(cfg))
    table = json.loads((tmp_path / "table3.json").read_text())
    rows = table["rows"]
    assert [(r["method"], r["target_seed"]) for r in rows] == [
        ("q_learning", 0), ("q_learning", 3), ("q_learning", 4), ("sarsa", 0), ("sarsa", 3), ("sarsa", 4)]
    assert len({tuple(r["target"]) for r in rows if r["method"] == "q_learning"}) == 3  # three different targets
    agg = table["aggregate"]["q_learning"]
    assert agg["seeds"] == 3 and agg["targets"] == 3
    lo, hi = agg["delta_pct"]["ci95"]
    assert lo <= agg["delta_pct"]["mean"] <= hi
    assert (tmp_path / "runs" / "q_learning_s1").is_dir() and (tmp_path / "runs" / "q_learning_s1_t3").is_dir()
    assert "95 % t-interval of the mean accuracy error" in (tmp_path / "table3.md").read_text()
    with open(tmp_path / "learning_curves.csv") as fh:
        curve = [r for r in csv.DictReader(fh) if r["method"] == "sarsa"]
    assert len(curve) == 12 and all(r["runs"] == "3" for r in curve)
    assert float(curve[0]["error_lo"]) <= float(curve[0]["error_mean"]) <= float(curve[0]["error_hi"])
    for fig in ("fig5_reward.png", "fig6_error.png"):
        assert (tmp_path / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert str(tmp_path / "fig6_error.png") in out["curves"]
