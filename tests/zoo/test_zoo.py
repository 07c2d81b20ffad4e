"""The shipped agents: every entry loads and replays its recorded evaluation within its regression band; a damaged,
missing or mismatched file, an unknown name and an agent on the wrong suite are one-line errors."""

import json
import shutil

import pytest
import torch

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.zoo.agents import check_entry, load_entry, plain_tensors
from nrnh_torchrl.zoo.manifest import ZOO_DIR, entries, entry, resolve

ZOO_LIMIT_BYTES = 40 * 1024 * 1024
NAMES = sorted(entries())


def test_the_zoo_ships_agents_of_every_work_within_its_size_limit():
    works = {e.record["work"] for e in entries().values()}
    assert {"nrnh-ar", "ur3"} <= works
    size = sum(p.stat().st_size for p in ZOO_DIR.rglob("*") if p.is_file())
    assert size <= ZOO_LIMIT_BYTES, f"zoo/ holds {size / 2**20:.1f} MiB"
    for e in entries().values():
        ev = e.record["evaluation"]
        assert ev["successes"] == ev["outcomes"].count("S") and len(ev["outcomes"]) == ev["n"]
        assert ev["success_ci"][0] <= ev["success_rate"] <= ev["success_ci"][1]
        assert e.record["command"].startswith("python train.py")


@pytest.mark.parametrize("name", NAMES)
def test_each_entry_replays_its_recorded_evaluation(name):
    result = check_entry(entry(name), episodes=8)
    assert result["ok"], result
    assert result["same_outcomes"] >= result["n"] - 1, result


@pytest.mark.parametrize("name", NAMES)
def test_zoo_files_hold_tensors_only(name):
    for spec in entry(name).files.values():
        torch.load(ZOO_DIR / spec["path"], map_location="cpu", weights_only=True)  # raises on a pickled class


def test_an_unknown_name_lists_the_known_ones():
    with pytest.raises(ConfigError, match=r"zoo:nope: no such zoo agent; known: .*car_trifold_s1"):
        entry("zoo:nope")


@pytest.fixture()
def zoo_copy(tmp_path):
    root = tmp_path / "zoo"
    shutil.copytree(ZOO_DIR, root)
    return root


def test_a_damaged_weight_file_names_its_entry(zoo_copy):
    agent = zoo_copy / entry("ur3_q_learning_s1").files["agent"]["path"]
    data = bytearray(agent.read_bytes())
    data[len(data) // 2] ^= 0xFF
    agent.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match=r"zoo entry 'ur3_q_learning_s1': .*SHA-256 .*damaged or the manifest"):
        resolve("zoo:ur3_q_learning_s1", root=zoo_copy)
    agent.unlink()
    with pytest.raises(CheckpointError, match="agent file .* is missing"):
        resolve("zoo:ur3_q_learning_s1", root=zoo_copy)


def test_a_manifest_that_disagrees_with_its_file_is_refused(zoo_copy):
    manifest = json.loads((zoo_copy / "manifest.json").read_text())
    manifest["agents"]["ur3_sarsa_s1"]["seed"] = 99
    (zoo_copy / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(CheckpointError, match="trained with seed 1, the manifest says 99"):
        load_entry(entry("ur3_sarsa_s1", root=zoo_copy))


def test_a_car_agent_on_a_spherenav_suite_names_both_observations():
    from nrnh_torchrl.evaluation.compose import evaluate_config
    from nrnh_torchrl.evaluation.suite_run import run_suite

    cfg = evaluate_config("zero_shot", ["checkpoint=zoo:car_trifold_s1"])
    with pytest.raises(CheckpointError, match=r"zoo:car_trifold_s1 is a nrnh-ar trifold agent reading observations "
                                              r"\(10,\).*suite zero_shot's envs give shape \(31,\)"):
        run_suite(cfg, "unused")


def test_plain_tensors_turns_numpy_into_tensors():
    import numpy as np

    out = plain_tensors({"a": np.arange(3), "b": [np.float64(0.5)], "c": "x"})
    assert torch.equal(out["a"], torch.arange(3)) and out["b"] == [0.5] and out["c"] == "x"


def test_the_car_agent_exports_with_its_cnns(tmp_path):
    from nrnh_torchrl.export.cli import main

    assert main(["checkpoint=zoo:car_trifold_s1", "decisions=2", "real=0", f"out={tmp_path}"]) == 0
    report = json.loads((tmp_path / "export_report.json").read_text())
    assert report["ok"] and report["actor_inputs"] == 10
    assert {"car_decision", "car_actor", "cnn2", "cnn1", "car_target"} <= set(report["graphs"])


@pytest.mark.parametrize("name", [n for n in NAMES if entry(n).kind == "offpolicy"])
def test_spherenav_agents_run_a_suite_and_export(name, tmp_path):
    from nrnh_torchrl.evaluation.compose import evaluate_config
    from nrnh_torchrl.evaluation.suite_run import run_suite
    from nrnh_torchrl.export.cli import main

    result = run_suite(evaluate_config("trained_env", [f"checkpoint=zoo:{name}", "episodes=2", "workers=1",
                                                       "plots=false"]), tmp_path / "eval")
    assert result["checkpoint"] == f"zoo:{name}" and result["configurations"][0]["n"] == 2
    assert main([f"checkpoint=zoo:{name}", "decisions=2", "real=2", f"out={tmp_path / 'export'}"]) == 0
