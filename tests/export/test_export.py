"""Policy export: TorchScript / ONNX files reproduce PyTorch, the report is complete, bad input is one line."""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.export import car_actor, export_car, export_policy, load_actor, load_policy
from nrnh_torchrl.export.car import CarDecision, load_perception, mlp_from_state_dict
from nrnh_torchrl.export.cli import main
from nrnh_torchrl.export.formats import ort_session
from nrnh_torchrl.export.policy import eval_policy_actions, real_observations
from nrnh_torchrl.models.cnn import build_model, model_record
from nrnh_torchrl.nrnh.vision import concat_views
from tests.conftest import ROOT, TINY, compose_cfg

pytest.importorskip("onnxruntime")
TOL = 1e-5
GRAPH_FIELDS = {"files", "file_bytes", "inputs", "outputs", "parameter_count", "weight_bytes", "peak_memory",
                "latency", "diff_vs_pytorch", "checked_decisions"}


@pytest.fixture(scope="module")
def run_dirs(tmp_path_factory) -> dict[str, Path]:
    """Tiny real SphereNav trainings (SAC, TD3, DDPG; 200 frames) with their checkpoints."""
    out = {}
    for algo in ("sac", "td3", "ddpg"):
        run_dir = tmp_path_factory.mktemp(f"run_{algo}")
        overrides = [o for o in TINY if not o.startswith("logger=")]
        run(compose_cfg(overrides + ["logger=none", "env=spherenav_final", f"algo={algo}", "train.total_frames=200",
                                     "eval.every_frames=1000"]), run_dir=run_dir)
        out[algo] = run_dir
    return out


@pytest.fixture(scope="module")
def policy_export(run_dirs, tmp_path_factory) -> tuple[Path, dict]:
    out = tmp_path_factory.mktemp("policy_export")
    return out, export_policy(run_dirs["sac"], out, decisions=30, quantize=True, real=100)


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_deployed_module_equals_eval_policy(run_dirs, algo):
    policy = load_policy(run_dirs[algo])
    try:
        obs = real_observations(policy.checkpoint, 50, seed=3)
        with torch.no_grad():
            mine = policy.module(obs)
        theirs = eval_policy_actions(policy.agent, obs)  # frozen VecNormV2 + parts.eval_policy
    finally:
        policy.close()
    assert mine.shape == (50, 2)
    assert float((mine - theirs).abs().max()) <= TOL
    assert "VecNormV2" in policy.normalisation


def test_policy_files_match_pytorch_and_report_is_complete(policy_export):
    out, report = policy_export
    assert json.loads((out / "export_report.json").read_text()) == json.loads(json.dumps(report))
    assert report["ok"] and report["failures"] == []
    g = report["policy"]
    assert GRAPH_FIELDS <= set(g)
    for backend in ("pytorch", "torchscript", "onnxruntime"):
        assert {"median_ms", "p99_ms"} <= set(g["latency"][backend])
        assert g["latency"][backend]["median_ms"] <= g["latency"][backend]["p99_ms"]
    for backend in ("torchscript", "onnxruntime"):
        for inputs in ("random", "real"):
            entry = g["diff_vs_pytorch"][backend][inputs]
            assert entry["within_tolerance"] is True and entry["max_abs_diff"] <= TOL
    assert g["checked_decisions"] == {"random": 256, "real": 100}
    assert g["parameter_count"] > 0 and g["weight_bytes"] >= 4 * g["parameter_count"]
    assert g["peak_memory"]["pytorch"]["total_peak_bytes"] >= g["weight_bytes"]
    assert report["deployed_vs_eval_policy"]["within_tolerance"] is True
    assert report["quantized"]["success_rate_change"] is None and report["quantized"]["success_rate_note"]
    assert report["memory_method"] and report["latency_method"]

    # the files themselves, read back independently of the exporter
    policy = load_policy(report["checkpoint"])
    try:
        obs = real_observations(policy.checkpoint, 20, seed=11)
        with torch.no_grad():
            ref = policy.module(obs).numpy()
    finally:
        policy.close()
    scripted = torch.jit.load(str(out / "policy.pt"))
    with torch.no_grad():
        assert np.abs(scripted(obs).numpy() - ref).max() <= TOL
    onnx_out = ort_session(out / "policy.onnx").run(None, {"observation": obs.numpy()})[0]
    assert np.abs(onnx_out - ref).max() <= TOL


def test_export_fails_loudly_when_a_file_does_not_reproduce_pytorch(run_dirs, tmp_path, monkeypatch, capsys):
    import nrnh_torchrl.export.formats as formats

    real_session = formats.ort_session

    class Off:  # an onnxruntime session whose outputs are 1e-3 off
        def __init__(self, path):
            self.inner = real_session(path)

        def run(self, names, feed):
            return [o + 1e-3 for o in self.inner.run(names, feed)]

    monkeypatch.setattr(formats, "ort_session", Off)
    assert main([f"checkpoint={run_dirs['td3']}", f"out={tmp_path}", "decisions=5", "real=10"]) == 1
    err = _error_line(capsys)
    assert "onnxruntime.random" in err and "onnxruntime.real" in err
    report = json.loads((tmp_path / "export_report.json").read_text())
    assert report["ok"] is False and len(report["failures"]) == 2
    assert report["policy"]["diff_vs_pytorch"]["onnxruntime"]["real"]["within_tolerance"] is False


def _error_line(capsys) -> str:
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


def test_cli_refuses_unknown_key_and_bad_value(capsys):
    assert main(["checkpoint=x", "bogus=1"]) == 2
    err = _error_line(capsys)
    assert "'bogus'" in err and "checkpoint" in err and "decisions" in err
    assert main(["checkpoint=x", "decisions=many"]) == 2
    assert "decisions='many'" in _error_line(capsys)
    assert main(["out=y"]) == 2
    assert "checkpoint=" in _error_line(capsys)


def test_cli_missing_or_corrupt_checkpoint_names_the_file(tmp_path, capsys):
    missing = tmp_path / "nope.pt"
    assert main([f"checkpoint={missing}"]) == 2
    assert str(missing) in _error_line(capsys)
    corrupt = tmp_path / "checkpoints" / "ckpt_0000000100.pt"
    corrupt.parent.mkdir()
    corrupt.write_bytes(b"not a zip file")
    assert main([f"checkpoint={corrupt}"]) == 2
    err = _error_line(capsys)
    assert str(corrupt) in err and "corrupt" in err
    perception = tmp_path / "perception"
    perception.mkdir()
    (perception / "cnn2.pt").write_bytes(b"\x00" * 10)
    assert main([f"checkpoint={perception}"]) == 2
    assert str(perception / "cnn2.pt") in _error_line(capsys)


def test_module_entry_point_exit_status(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "nrnh_torchrl.export", "checkpoint=x", "color=red"],
                          cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and "unknown key 'color'" in proc.stderr


def test_actor_files_load_as_state_dict_or_module(tmp_path):
    actor = car_actor(seed=0)
    x = torch.randn(5, 6)
    torch.save(actor.state_dict(), tmp_path / "sd.pt")
    torch.save({"state_dict": actor.state_dict()}, tmp_path / "wrapped.pt")
    torch.save(actor, tmp_path / "module.pt")
    with torch.no_grad():
        for name in ("sd.pt", "wrapped.pt", "module.pt"):
            assert torch.equal(load_actor(tmp_path / name)(x), actor(x)), name
    with pytest.raises(ValueError, match="chain"):
        mlp_from_state_dict({"a.weight": torch.zeros(4, 6), "b.weight": torch.zeros(1, 5)})


@pytest.fixture(scope="module")
def car_export(tmp_path_factory) -> tuple[Path, dict, CarDecision]:
    """Export with a randomly initialised CNN2 record (no CNN training in tests) and the random default actor."""
    folder = tmp_path_factory.mktemp("perception")
    torch.manual_seed(0)
    cnn2 = build_model("cnn2", input_size=[150, 150], n_classes=4)
    torch.save(model_record(cnn2, "cnn2", {"input_size": [150, 150], "n_classes": 4}, [150, 150]), folder / "cnn2.pt")
    out = folder / "export"
    report = export_car(folder / "cnn2.pt", None, out, decisions=5, real=2, seed=0, quantize=True)
    return out, report, CarDecision(cnn2.eval(), car_actor(seed=0), (150, 150))


def test_car_export_report(car_export):
    out, report, _ = car_export
    assert report["ok"], report["failures"]
    assert report["actor"] == "random (no actor given)"
    assert set(report["graphs"]) == {"car_decision", "car_actor", "cnn2"}
    for name, g in report["graphs"].items():
        assert GRAPH_FIELDS <= set(g), name
        assert (out / f"{name}.pt").is_file() and (out / f"{name}.onnx").is_file()
        assert g["checked_decisions"]["real"] == 2
    assert report["graphs"]["cnn2"]["inputs"]["o_co"]["shape"] == [1, 1, 150, 150]
    assert report["graphs"]["car_decision"]["inputs"]["views"] == {"shape": [3, 150, 150], "dtype": "uint8"}
    t = report["targets"]
    assert t["decision_latency_ms"]["target"] == 2.0 and set(t["decision_latency_ms"]["met"]) == {
        "pytorch", "torchscript", "onnxruntime"}
    assert t["weight_bytes_cnn2_plus_actor"]["float32"] > 1_000_000  # CNN2 as specified is ~40 MB
    assert not t["weight_bytes_cnn2_plus_actor"]["met"]
    q = report["quantized"]
    assert q["success_rate_change"] is None and q["quantized_part"].startswith("actor")
    assert q["state_dict_bytes"]["int8"] < q["state_dict_bytes"]["float32"]


def test_smaller_cnn2_variant_exports_through_the_onnx_safe_resize(tmp_path):
    torch.manual_seed(1)
    small = build_model("cnn2", input_size=[64, 64], n_classes=4)  # 150 x 450 O_co -> 64 x 64: no integer factor
    report = export_car(small, car_actor(seed=1), tmp_path, decisions=3, real=0)
    assert report["ok"], report["failures"]
    assert report["graphs"]["cnn2"]["parameter_count"] < 2_000_000
    decision = CarDecision(small.eval(), car_actor(seed=1), (64, 64))
    assert decision.resize is not None
    views = torch.randint(0, 256, (3, 150, 150), dtype=torch.uint8)
    assert float((decision.o_co(views) - concat_views(views, (64, 64))).abs().max()) <= 1e-6


def test_car_export_refuses_an_actor_of_the_wrong_input_size(car_export, run_dirs, tmp_path, capsys):
    out, _, _ = car_export
    folder = out.parent  # holds cnn2.pt
    assert main([f"checkpoint={folder}", f"actor={run_dirs['sac']}", f"out={tmp_path}"]) == 2
    assert "does not take 6 floats" in _error_line(capsys)  # nor 10


def test_robot_loop_decides_without_torch(car_export, policy_export, tmp_path):
    out, _, decision = car_export
    gen = torch.Generator().manual_seed(5)
    views = torch.randint(0, 256, (3, 150, 150), dtype=torch.uint8, generator=gen)
    with torch.no_grad():
        expected = float(decision(views, torch.tensor([0.1]))[0][0])
        free = float(decision.actor(torch.tensor([[1.0, 1.0, 0.0, 0.0, 0.0, 0.0]]))[0, 0])
    np.save(tmp_path / "views.npy", views.numpy())
    script = (
        "import sys, numpy as np\n"
        f"sys.path.insert(0, {str(ROOT / 'deploy')!r})\n"
        "import robot_loop\n"
        f"brain = robot_loop.CarBrain({str(out)!r})\n"
        f"blocked = brain.decide(0.1, np.load({str(tmp_path / 'views.npy')!r}))\n"
        "free = brain.decide(1.0, None)\n"
        f"policy = robot_loop.SphereNavBrain({str(policy_export[0])!r}).decide(np.zeros(31, np.float32))\n"
        "assert 'torch' not in sys.modules, 'torch was imported'\n"
        "print(blocked[0], blocked[1], free[0], free[1], *policy)\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    blocked_value, blocked_cmd, free_value, free_cmd, *action = proc.stdout.split()
    assert abs(float(blocked_value) - expected) <= TOL and abs(float(free_value) - free) <= TOL
    assert blocked_cmd in ("forward", "left", "right", "back") and free_cmd in ("forward", "left", "right", "back")
    assert len(action) == 2


def test_robot_loop_action_bins_match_the_env():
    from envs.car.actions import ACTION_NAMES, continuous_to_index

    spec = importlib.util.spec_from_file_location("robot_loop", ROOT / "deploy" / "robot_loop.py")
    robot_loop = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(robot_loop)
    assert robot_loop.ACTION_NAMES == ACTION_NAMES
    for value in np.linspace(-1.0, 1.0, 81):
        assert robot_loop.action_to_command(float(value)) == ACTION_NAMES[continuous_to_index(float(value), 4)]


def test_an_actor_that_reads_the_previous_action_exports_and_runs_on_the_robot(car_export, tmp_path):
    """The car envs' default observation ends with the previous macro action's one-hot: 10 actor inputs."""
    folder = car_export[0].parent
    actor = car_actor(n_in=10, seed=2)
    report = export_car(folder / "cnn2.pt", actor, tmp_path, decisions=3, real=2, seed=0)
    assert report["ok"], report["failures"]
    assert report["actor_inputs"] == 10
    assert set(report["graphs"]["car_decision"]["inputs"]) == {"views", "distance", "previous_action"}
    cnn2 = load_perception(folder / "cnn2.pt")[0]
    decision = CarDecision(cnn2, actor, (150, 150), previous_action=True)
    views = torch.randint(0, 256, (3, 150, 150), dtype=torch.uint8, generator=torch.Generator().manual_seed(3))
    with torch.no_grad():
        after_left = float(decision(views, torch.tensor([0.1]), torch.tensor([0.0, 1.0, 0.0, 0.0]))[0][0])
        free_first = float(actor(torch.tensor([[1.0, 1.0, 0, 0, 0, 0, 0, 0, 0, 0]]))[0, 0])
    np.save(tmp_path / "views.npy", views.numpy())
    script = (
        "import sys, numpy as np\n"
        f"sys.path.insert(0, {str(ROOT / 'deploy')!r})\n"
        "import robot_loop\n"
        f"brain = robot_loop.CarBrain({str(tmp_path)!r})\n"
        f"blocked = brain.decide(0.1, np.load({str(tmp_path / 'views.npy')!r}), 'left')\n"
        "free = brain.decide(1.0, None, None)\n"
        "print(brain.uses_previous, blocked[0], free[0])\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    uses, blocked, free = proc.stdout.split()
    assert uses == "True" and abs(float(blocked) - after_left) <= TOL and abs(float(free) - free_first) <= TOL


def test_robot_loop_drives_the_exported_policy_in_simulation_under_perturbations(policy_export):
    out, report = policy_export
    assert report["env_config"]["id"] == "SphereNav-v0"
    loop = [sys.executable, str(ROOT / "deploy" / "robot_loop.py"), str(out), "--sim", "2"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    clean = subprocess.run(loop, capture_output=True, text=True, timeout=300, env=env)
    assert clean.returncode == 0, clean.stderr
    counts = json.loads(clean.stdout.strip().splitlines()[-1])
    assert counts["episodes"] == 2 and counts["success"] + counts["collision"] + counts["timeout"] == 2
    perturbed = subprocess.run([*loop, "--perturb", '{"lidar_noise_m": 0.05, "action_delay_steps": 2}'],
                               capture_output=True, text=True, timeout=300, env=env)
    assert perturbed.returncode == 0, perturbed.stderr
    bad = subprocess.run([*loop, "--perturb", '{"lidar_noise_m": -1}'], capture_output=True, text=True,
                         timeout=300, env=env)
    assert bad.returncode == 2
    assert "perturb.lidar_noise_m=-1 is invalid" in bad.stderr.strip().splitlines()[-1]
