"""Randomised against unrandomised agents on the robustness suite (nrnh_torchrl/studies/randomisation_paired.py),
on crafted suite folders."""

import csv
import json

import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.studies.randomisation_paired import main, paired_table, report

NAMES = {"s": "success", "c": "collision", "t": "timeout"}


def _suite(folder, outcomes_by_config, env="spherenav_stage5", seed=99, agent_seed=1):
    """An evaluate.py suite=robustness folder whose configurations had these episode outcomes."""
    folder.mkdir(parents=True)
    configs = [{"id": cid, "axis": "combined" if cid == "RB-HW" else "lidar_noise", "value": None, "seed": seed,
                "n": len(o), "success_rate": o.count("s") / len(o),
                "episodes": [{"index": i, "outcome": NAMES[x]} for i, x in enumerate(o)]}
               for cid, o in outcomes_by_config.items()]
    (folder / "results.json").write_text(json.dumps({"trained_env": env, "agent_seed": agent_seed,
                                                     "configurations": configs}))
    return folder


def test_pooled_success_retention_and_paired_counts(tmp_path):
    w = [_suite(tmp_path / "with_s1", {"RB-LN-0.00": "ssss", "RB-HW": "ssst"}),
         _suite(tmp_path / "with_s2", {"RB-LN-0.00": "ssst", "RB-HW": "ssts"}, agent_seed=2)]
    wo = [_suite(tmp_path / "plain_s1", {"RB-LN-0.00": "ssss", "RB-HW": "sctt"}),
          _suite(tmp_path / "plain_s2", {"RB-LN-0.00": "sscs", "RB-HW": "tsct"}, agent_seed=2)]
    rows = {r["id"]: r for r in paired_table(w, wo, "RB-LN-0.00")}
    hw = rows["RB-HW"]
    assert (hw["with_successes"], hw["with_n"], hw["without_successes"]) == (6, 8, 2)
    assert (hw["with_lo"], hw["with_hi"]) == pytest.approx(wilson_interval(6, 8))
    assert hw["with_retention"] == pytest.approx((6 / 8) / (7 / 8))
    assert hw["without_retention"] == pytest.approx((2 / 8) / (7 / 8))
    # seed 1: only with at 1, 2; seed 2: only with at 0, 3; only without: none
    assert (hw["only_with"], hw["only_without"]) == (4, 0)
    assert hw["p"] == pytest.approx(2 / 16)
    paths = report(w, wo, out=tmp_path / "out")
    md = paths["markdown"].read_text()
    assert "keep 0.857 of their unperturbed success on RB-HW (target ≥ 0.9): **not met**" in md
    # the unrandomised agents lose 5 episodes and gain none against their own reference: p = 2 / 2**5 = 0.0625,
    # too few to call it a measured drop
    assert (hw["without_lost"], hw["without_gained"]) == (5, 0)
    assert "5 lost, 0 gained, exact McNemar p 0.062): they fall **no further**" in md
    assert "**inside** that interval" in md
    assert "| RB-HW | combined |  | 0.750 [0.409, 0.929] | 0.75 / 0.75 | 0.250 [" in md
    with open(paths["csv"]) as fh:
        assert [r["id"] for r in csv.DictReader(fh)] == ["RB-LN-0.00", "RB-HW"]


def test_falling_further_needs_a_measured_drop_of_the_unrandomised_agents(tmp_path):
    w = [_suite(tmp_path / "with", {"RB-LN-0.00": "ssssssssst", "RB-HW": "sssssssstt"})]
    wo = [_suite(tmp_path / "plain", {"RB-LN-0.00": "ssssssssst", "RB-HW": "sssttttttt"})]
    md = report(w, wo, out=tmp_path / "out")["markdown"].read_text()
    # 6 lost, 0 gained: p = 2 / 2**6 < 0.05, and they keep 3/9 against the randomised agents' 8/9
    assert "keep 0.333 (their own episodes, RB-LN-0.00 against RB-HW: 6 lost, 0 gained, exact McNemar p 0.031): " \
           "they fall **further**" in md
    assert "keep 0.889 of their unperturbed success on RB-HW (target ≥ 0.9): **not met**" in md


def test_agents_that_met_other_episodes_are_refused(tmp_path):
    w = [_suite(tmp_path / "a", {"RB-LN-0.00": "ss", "RB-HW": "ss"})]
    with pytest.raises(ConfigError, match=r"not run the same episodes of RB-LN-0.00 \(seed, n: 99, 2 against 7, 2\)"):
        paired_table(w, [_suite(tmp_path / "b", {"RB-LN-0.00": "ss", "RB-HW": "ss"}, seed=7)], "RB-LN-0.00")
    with pytest.raises(ConfigError, match=r"agents of different envs \(spherenav_stage5 against spherenav_stage4\)"):
        paired_table(w, [_suite(tmp_path / "c", {"RB-LN-0.00": "ss", "RB-HW": "ss"}, env="spherenav_stage4")],
                     "RB-LN-0.00")
    with pytest.raises(ConfigError, match=r"agents of training seeds 1 and 2; give --with and --without in the same"):
        paired_table(w, [_suite(tmp_path / "d", {"RB-LN-0.00": "ss", "RB-HW": "ss"}, agent_seed=2)], "RB-LN-0.00")
    with pytest.raises(ConfigError, match=r"--with has 1 folders and --without 2"):
        paired_table(w, [tmp_path / "b", tmp_path / "c"], "RB-LN-0.00")


def test_a_folder_without_results_is_one_line_exit_2(tmp_path, capsys):
    assert main(["--with", str(tmp_path), "--without", str(tmp_path)]) == 2
    assert "holds no results.json" in capsys.readouterr().err
