"""``device=cpu | cuda | cuda:N | auto``: where the learner runs.

The device names resolve or are refused in one line; ``auto`` trains wherever torch can. The CUDA tests train,
resume and evaluate a GPU learner and run where torch sees a GPU; elsewhere they are skipped.
"""

from __future__ import annotations

import json

import pytest
import torch

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.config_check import check_config, learner_device
from nrnh_torchrl.core.device import misplaced, module_device, resolve_device
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.learner import Learner
from nrnh_torchrl.core.pipeline import run
from tests.conftest import compose_cfg

CUDA = torch.cuda.is_available()
needs_cuda = pytest.mark.skipif(not CUDA, reason="torch sees no CUDA GPU on this machine")


def test_auto_is_the_gpu_where_there_is_one_else_the_cpu():
    assert resolve_device("auto") == (torch.device("cuda") if CUDA else torch.device("cpu"))
    assert resolve_device("cpu") == torch.device("cpu")


@pytest.mark.parametrize("bad", ["gpu", "cuda:x", "cuda:-1", "tpu:0", 3, None])
def test_an_unknown_device_is_refused_naming_the_allowed_ones(bad):
    with pytest.raises(ConfigError, match=r"is invalid; allowed: cpu, cuda, cuda:<index> or auto$"):
        resolve_device(bad)


@pytest.mark.skipif(CUDA, reason="this machine has a GPU")
@pytest.mark.parametrize("spec", ["cuda", "cuda:0"])
def test_cuda_without_a_gpu_says_so_and_how_to_run_on_the_cpu(spec):
    with pytest.raises(ConfigError, match=r"torch sees no CUDA GPU on this machine .*run on the CPU with device=cpu"):
        resolve_device(spec)


def _pretend_one_gpu(monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: 1)


def test_a_gpu_index_beyond_the_visible_ones_is_refused(monkeypatch):
    _pretend_one_gpu(monkeypatch)
    with pytest.raises(ConfigError, match=r"device='cuda:1': torch sees 1 CUDA GPU\(s\) \(indices 0-0\)"):
        resolve_device("cuda:1")


TABULAR = ["algo=q_learning", "env=ur3_reach"]  # no network sizes to shrink


@pytest.mark.parametrize(("overrides", "message"), [
    (["env=car_static_a"], r"device='cuda' runs the off-policy learner .* job='trifold' .*allowed here: device=cpu"),
    (TABULAR, r"algo.kind='tabular', which trains on the CPU"),
    (["train.collector=async"], r"device='cuda' cannot be combined with train.collector=async .*train.collector=sync"),
])
def test_what_stays_on_the_cpu_is_refused_with_a_gpu_learner(overrides, message, tiny, monkeypatch):
    """The config check's decisions where torch would see a GPU (availability faked; no GPU is touched)."""
    cfg = compose_cfg((overrides if overrides is TABULAR else tiny + overrides) + ["device=cuda"])
    _pretend_one_gpu(monkeypatch)
    with pytest.raises(ConfigError, match=message):
        check_config(cfg)


def test_auto_means_the_cpu_for_what_trains_there(tiny, monkeypatch):
    _pretend_one_gpu(monkeypatch)
    assert learner_device(compose_cfg(tiny + ["device=auto"])) == torch.device("cuda")
    for overrides in (tiny + ["env=car_static_a"], TABULAR, tiny + ["train.collector=async"]):
        assert learner_device(compose_cfg(overrides + ["device=auto"])) == torch.device("cpu"), overrides


def test_device_auto_trains_on_what_torch_sees(tiny, tmp_path):
    summary = run(compose_cfg(tiny + ["device=auto"]), run_dir=tmp_path)
    assert summary["frames"] == 300 and summary["updates"] == 250
    assert summary["device"] == ("cuda" if CUDA else "cpu")


# ------------------------------------------------------------------ on a GPU
@needs_cuda
@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_every_learner_tensor_is_built_on_the_gpu(algo, stage1_env):
    cfg = compose_cfg([f"algo={algo}", "env=spherenav_stage1"])
    from omegaconf import OmegaConf

    algo_cfg = OmegaConf.to_container(cfg.algo, resolve=True)
    device = torch.device("cuda")
    parts = build_algorithm(algo_cfg, stage1_env, device)
    assert not misplaced(device, parts.loss, parts.explore_policy, parts.eval_policy)
    assert all(p.device.type == "cuda" for g in parts.groups.values() for grp in g.optimizer.param_groups
               for p in grp["params"])
    batch = stage1_env.fake_tensordict().expand(64).clone().to(device)
    batch["action"] = torch.rand_like(batch["action"]) * 2 - 1
    learner = Learner(parts)
    before = {k: v.clone() for k, v in parts.loss.state_dict().items() if k.startswith("target_")}
    for _ in range(2):
        losses = learner.update(batch)
    assert all(torch.isfinite(torch.tensor(v)) for v in losses.values())
    after = parts.loss.state_dict()
    assert any(not torch.equal(before[k], after[k]) for k in before), "the target networks did not move"


@needs_cuda
@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_a_gpu_run_trains_resumes_and_its_checkpoint_loads_on_the_cpu(algo, tiny, tmp_path):
    from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent

    full = run(compose_cfg(tiny + [f"algo={algo}", "device=cuda"]), run_dir=tmp_path)
    assert full["frames"] == 300 and full["updates"] == 250
    mgr = CheckpointManager(tmp_path)
    state = torch.load(mgr.list()[-1], map_location="cpu", weights_only=False)
    assert "cuda" in state["rng"]
    # killed after its 200-frame checkpoint: the resumed run learns on the GPU again and ends as the full one
    mgr.path_for(300).unlink()
    (tmp_path / "summary.json").unlink()
    resumed = run(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["frames"] == 300 and resumed["updates"] == 250
    assert json.loads((tmp_path / "summary.json").read_text())["device"] == "cuda"
    # evaluation and export build the agent on the CPU
    agent = restore_agent(resolve_checkpoint(str(tmp_path)))
    assert module_device(agent.parts.loss).type == "cpu"
