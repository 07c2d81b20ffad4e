"""Paired comparison of two configurations' re-tests (nrnh_torchrl/studies/retest_paired.py) on crafted folders."""

import csv
import json

import pytest

from nrnh_torchrl.studies.retest_paired import main, paired_report, paired_rows


def _run(root, name, seed, outcomes_by_frames, final, env="spherenav_stage1", config_seed=7):
    """A finished run folder whose re-tests at each frames had these episode outcomes (s = success, c, t)."""
    run = root / name
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"algo": "sac", "env": env, "seed": seed, "frames": final,
                                                  "eval": {"n": 1, "success_rate": 0.0}}))
    names = {"s": "success", "c": "collision", "t": "timeout"}
    for frames, outcomes in outcomes_by_frames.items():
        out = run / "eval" / "retest" / str(frames)
        out.mkdir(parents=True)
        config = {"id": "trained", "seed": config_seed, "n": len(outcomes),
                  "episodes": [{"index": i, "outcome": names[o]} for i, o in enumerate(outcomes)]}
        (out / "results.json").write_text(json.dumps({"trained_env": env, "configurations": [config]}))


def test_discordant_pairs_per_seed_and_pooled(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    _run(a, "s1", 1, {100: "tttt", 200: "sssscs"}, final=200)
    _run(b, "s1", 1, {100: "ssss", 200: "sctsss"}, final=200)
    _run(a, "s2", 2, {200: "ssssss"}, final=200)
    _run(b, "s2", 2, {200: "sstttt"}, final=200)
    _run(b, "s3", 3, {200: "ssssss"}, final=200)  # only in B: not compared
    rows = paired_rows(a, b)
    assert [(r["seed"], r["frames"]) for r in rows] == [(1, 200), (2, 200), ("pooled", "final")]
    s1, s2, pooled = rows
    # seed 1: A solves 0-3 and 5; B solves 0, 3, 4, 5 -> only A: 1, 2; only B: 4
    assert (s1["only_a"], s1["only_b"], s1["success_a"], s1["success_b"]) == (2, 1, 5 / 6, 4 / 6)
    assert s1["p"] == pytest.approx(1.0)
    assert (s2["only_a"], s2["only_b"]) == (4, 0)
    assert s2["p"] == pytest.approx(2 / 16)
    assert (pooled["n"], pooled["only_a"], pooled["only_b"]) == (12, 6, 1)
    assert pooled["success_a"] == pytest.approx(11 / 12) and pooled["success_b"] == pytest.approx(6 / 12)
    assert pooled["p"] == pytest.approx(2 * (1 + 7) / 2**7)
    every = paired_rows(a, b, "all")
    assert [(r["seed"], r["frames"]) for r in every][:2] == [(1, 100), (1, 200)]
    assert (every[0]["only_a"], every[0]["only_b"]) == (0, 4)
    assert [(r["seed"], r["frames"]) for r in paired_rows(a, b, "100")] == [(1, 100), ("pooled", "100")]


def test_report_files_and_cli(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    _run(a, "s1", 1, {50: "ss"}, final=50)
    _run(b, "s1", 1, {50: "st"}, final=50)
    paths = paired_report(a, b, out_dir=tmp_path / "out")
    with open(paths["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert [(r["seed"], r["only_a"], r["only_b"]) for r in rows] == [("1", "1", "0"), ("pooled", "1", "0")]
    assert main([str(a), str(b)]) == 0
    assert "solved only by A" in capsys.readouterr().out and (a / "retest_paired.md").is_file()


@pytest.mark.parametrize("field", ["env", "config_seed", "n"])
def test_episodes_that_differ_are_refused(tmp_path, field):
    a, b = tmp_path / "a", tmp_path / "b"
    _run(a, "s1", 1, {50: "sss"}, final=50)
    kwargs = {"env": {"env": "spherenav_stage2"}, "config_seed": {"config_seed": 8}, "n": {}}[field]
    _run(b, "s1", 1, {50: "ss" if field == "n" else "sss"}, final=50, **kwargs)
    with pytest.raises(Exception, match="did not run the same episodes"):
        paired_rows(a, b)


def test_bad_input_fails_clearly(tmp_path, capsys):
    a, b, empty = tmp_path / "a", tmp_path / "b", tmp_path / "empty"
    empty.mkdir()
    _run(a, "s1", 1, {50: "s"}, final=50)
    _run(b, "s2", 2, {50: "s"}, final=50)
    assert main([str(a), str(empty)]) == 2
    assert "no re-tested checkpoint" in capsys.readouterr().err
    assert main([str(a), str(b)]) == 2
    assert "share no re-tested (seed, frames)" in capsys.readouterr().err
    assert main([str(a), str(a), "--frames", "last"]) == 2
    assert "--frames 'last' is invalid; allowed: final, all or a frame count" in capsys.readouterr().err
    _run(a, "again", 1, {50: "s"}, final=50)
    assert main([str(a), str(b)]) == 2
    assert "two re-tested runs of seed 1" in capsys.readouterr().err
