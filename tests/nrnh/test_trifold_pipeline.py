"""The tri-fold pipeline: composition, phase hand-over, warm starts, refusals and a short end-to-end run."""

from __future__ import annotations

import json

import pytest
import torch
from omegaconf import OmegaConf
from tensordict import TensorDict

from nrnh_torchrl.core.checkpoint import atomic_save, load_checkpoint
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.jobs import job_name
from nrnh_torchrl.models.cnn import build_model, model_record
from nrnh_torchrl.nrnh.handover import build_twin_nets, load_into_stock_
from nrnh_torchrl.nrnh.phases import phase_parts
from nrnh_torchrl.nrnh.ssl_policy import SafeRandomPolicy, bin_centre
from nrnh_torchrl.nrnh.trifold import trifold_job
from nrnh_torchrl.nrnh.trifold_env import car_env_config, make_car_env
from tests.conftest import compose_cfg, run_train_subprocess

# a tri-fold run small enough for a unit test: ground-truth collision case, tiny nets, a few steps per phase
TINY_TRIFOLD = [
    "logger=none",
    "pipeline.perception.cnn2_in_loop=false",
    "pipeline.ssl.budget.steps=15",
    "pipeline.usl.budget.steps=15",
    "pipeline.drl.budget.episodes=2",
    "eval.episodes=2",
    "pipeline.phase_eval_episodes=2",
    "algo.hidden_sizes=[16,16]",
    "env.params.max_steps=8",
]


def _weights(params: TensorDict) -> list[torch.Tensor]:
    return [v for k, v in params.items(True, True) if k[-1] == "weight"]


def _params(module: torch.nn.Module) -> TensorDict:
    return TensorDict.from_module(module).clone()


def test_defaults_select_the_trifold_pipeline_on_the_car_and_a_training_run_elsewhere():
    cfg = compose_cfg([])
    assert cfg.env.name == "car_static_a" and cfg.algo.name == "nrnh" and job_name(cfg) == "trifold"
    assert list(cfg.pipeline.phases) == ["ssl", "usl", "drl"]
    sphere = compose_cfg(["env=spherenav_stage1"])
    assert sphere.algo.name == "sac" and job_name(sphere) == "train"
    assert compose_cfg(["env=ur3_reach"]).algo.name == "q_learning"


def test_resume_picks_the_job_of_the_run_folder(tmp_path):
    (tmp_path / "sphere").mkdir()
    (tmp_path / "car").mkdir()
    (tmp_path / "car" / "trifold_config.json").write_text("{}")
    assert job_name(compose_cfg([f"resume={tmp_path / 'sphere'}"])) == "train"
    assert job_name(compose_cfg([f"resume={tmp_path / 'car'}"])) == "trifold"
    (tmp_path / "curriculum").mkdir()
    (tmp_path / "curriculum" / "curriculum_state.json").write_text("{}")
    # a curriculum run resumes as one, whatever the default job now is
    assert job_name(compose_cfg([f"resume={tmp_path / 'curriculum'}"])) == "curriculum"


def test_phase_and_order_overrides_compose():
    usl = compose_cfg(["phase=usl", "env=dynamic"])
    assert job_name(usl) == "trifold" and list(usl.pipeline.phases) == ["usl"] and usl.pipeline.require_init
    assert usl.env.name == "dynamic"
    order = compose_cfg(["pipeline.phases=[usl,ssl,drl]", "algo=td3"])
    assert list(order.pipeline.phases) == ["usl", "ssl", "drl"] and order.algo.name == "td3"
    assert compose_cfg(["phase=perception"]).perception.cnn2.dataset_size == 623
    assert compose_cfg([]).perception.cnn2.dataset_size < 623


def test_safe_random_policy_draws_only_the_allowed_actions():
    names = ["forward", "left", "right", "back"]
    policy = SafeRandomPolicy({0: ["forward"], 1: ["left", "right"], 2: ["left"], 3: ["right"], 4: ["back"]}, names)
    seen = {c: set() for c in range(5)}
    for _ in range(40):
        td = policy(TensorDict({"collision_case": torch.arange(5)}, batch_size=[5]))
        for c, a in enumerate(td["action"].reshape(-1).tolist()):
            seen[c].add(round(a, 3))
    assert seen[0] == {bin_centre(0, 4)} and seen[4] == {bin_centre(3, 4)}
    assert seen[1] == {bin_centre(1, 4), bin_centre(2, 4)}
    with pytest.raises(ValueError, match="unknown actions \\['jump'\\]"):
        SafeRandomPolicy({c: ["jump"] for c in range(5)}, names)


def _car(cfg_overrides: list[str] | None = None) -> tuple[dict, object]:
    plain = OmegaConf.to_container(compose_cfg(TINY_TRIFOLD + (cfg_overrides or [])), resolve=True)
    env = make_car_env(car_env_config(plain["env"], "continuous", None), plain["reward"], 1, None)
    return plain, env


def test_usl_starts_from_the_ssl_weights_with_a_fresh_real_actor():
    plain, env = _car()
    try:
        nets = build_twin_nets(env.action_spec, [16, 16], env.fake_tensordict())
        pipe = plain["pipeline"]
        ssl = {**pipe["ssl"], "actions": plain["env"]["params"]["actions"]}
        phase_parts("ssl", ssl, nets, plain["algo"], env, "collision_case", False)
        before = {k: _params(m) for k, m in nets.modules().items()}
        parts = phase_parts("usl", pipe["usl"], nets, plain["algo"], env, "collision_case", True)
        for name in ("actor", "critic", "real_critic"):
            assert (before[name] == _params(getattr(nets, name))).all(), name
        assert not (before["real_actor"] == _params(nets.real_actor)).all()
        assert parts.loss.actor is nets.actor and parts.loss.real_actor is nets.real_actor
    finally:
        env.close()


@pytest.mark.parametrize("algo", ["td3", "ddpg", "sac"])
def test_stock_losses_take_the_pretrained_weights(algo):
    plain, env = _car([f"algo={algo}"])
    try:
        nets = build_twin_nets(env.action_spec, [16, 16], env.fake_tensordict())
        parts = phase_parts("drl", plain["pipeline"]["drl"], nets, plain["algo"], env, "collision_case", True)
        actor = _weights(parts.loss.actor_network_params)
        mine = _weights(TensorDict.from_module(nets.actor))
        assert torch.equal(actor[0], mine[0])
        assert torch.equal(actor[-1][: mine[-1].shape[0]], mine[-1])  # SAC: the loc row of its 2-output head
        q = getattr(parts.loss, "qvalue_network_params", None)
        q = parts.loss.value_network_params if q is None else q
        first = list(q.values(True, True))[0]
        critic_w = list(TensorDict.from_module(nets.critic).values(True, True))[0]
        assert torch.equal(first[0] if q.batch_size else first, critic_w)
        if q.batch_size:  # twin Q: the second starts from the real critic
            real_w = list(TensorDict.from_module(nets.real_critic).values(True, True))[0]
            assert torch.equal(first[1], real_w)
    finally:
        env.close()


def test_handover_refuses_mismatched_layers():
    plain, env = _car(["algo=td3", "algo.hidden_sizes=[16,16,16]"])
    try:
        nets = build_twin_nets(env.action_spec, [16, 16], env.fake_tensordict())
        from nrnh_torchrl.algorithms import build_algorithm

        parts = build_algorithm(plain["algo"], env)
        with pytest.raises(ValueError, match="same hidden_sizes"):
            load_into_stock_(parts.loss, nets)
    finally:
        env.close()


def test_dqn_with_pretraining_is_refused_and_a_sphere_env_too(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match=r"algo='dqn' cannot use the SSL/USL networks.*pipeline.phases=\[drl\]"):
        trifold_job(compose_cfg(TINY_TRIFOLD + ["algo=dqn", "hydra.run.dir=x"]))
    with pytest.raises(ConfigError, match="runs on the car envs"):
        trifold_job(compose_cfg(TINY_TRIFOLD[:1] + ["env=spherenav_stage1", "pipeline.phases=[drl]"]))


def test_two_phase_run_end_to_end_then_a_warm_started_phase(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = run_train_subprocess(TINY_TRIFOLD + ["pipeline.phases=[ssl,usl]", "hydra.run.dir=outputs/a"], cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    summary = json.loads((tmp_path / "outputs/a/summary.json").read_text())
    assert summary["phases"] == ["ssl", "usl"] and summary["checkpoints"] == ["phases/1_ssl.pt", "phases/2_usl.pt"]
    for r in summary["phase_results"]:
        assert r["stopped_by"] in ("level", "budget") and r["steps"] >= 1 and r["eval"]["n"] == 2
        assert 0.0 <= r["level_final"] <= 1.0 and r["cpu_util"] > 0
    assert "| ssl | ssl |" in res.stdout and "final: success" in res.stdout
    usl = load_checkpoint(tmp_path / "outputs/a/phases/2_usl.pt")
    # phase=drl finds the newest USL checkpoint under outputs/ and starts from its weights
    res = run_train_subprocess(TINY_TRIFOLD + ["phase=drl", "hydra.run.dir=outputs/b"], cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    assert json.loads((tmp_path / "outputs/b/summary.json").read_text())["init_from"] == "outputs/a/phases/2_usl.pt"
    drl = load_checkpoint(tmp_path / "outputs/b/phases/1_drl.pt")
    assert set(drl["nets"]) == set(usl["nets"])


def test_evaluate_py_refuses_a_trifold_run_clearly(tmp_path):
    from nrnh_torchrl.core.errors import CheckpointError
    from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint

    (tmp_path / "phases").mkdir()
    (tmp_path / "trifold_config.json").write_text("{}")
    (tmp_path / "phases" / "1_ssl.pt").write_bytes(b"")
    for target in (tmp_path, tmp_path / "phases" / "1_ssl.pt"):
        with pytest.raises(CheckpointError, match="is a tri-fold \\(car\\) run"):
            resolve_checkpoint(target)


def test_a_warm_started_phase_without_a_checkpoint_fails_clearly(tmp_path):
    res = run_train_subprocess(["phase=usl", "env=dynamic", "logger=none"], cwd=tmp_path, timeout=120)
    assert res.returncode == 2
    assert "phase=usl warm-starts from a ssl checkpoint" in res.stderr and "init_from=" in res.stderr


def test_cnn2_in_the_loop_with_a_given_model_and_resume_skips_finished_phases(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    torch.manual_seed(0)
    cnn2 = build_model("cnn2", input_size=[150, 150], n_classes=4)
    atomic_save(model_record(cnn2, "cnn2", {"input_size": [150, 150], "n_classes": 4}, [150, 150]),
                tmp_path / "models/cnn2.pt")
    args = [a for a in TINY_TRIFOLD if "cnn2_in_loop" not in a] + [
        "pipeline.perception.models_dir=models", "pipeline.phases=[ssl,drl]"]
    first = trifold_job(compose_cfg(args), run_dir=tmp_path / "outputs/c")
    assert first["perception"]["cnn2_in_loop"] and first["phases"] == ["ssl", "drl"]
    (tmp_path / "outputs/c/phases/2_drl.pt").unlink()  # as if killed during the DRL phase
    resumed = trifold_job(compose_cfg(["resume=outputs/c"]))
    assert resumed["phases"] == ["ssl", "drl"] and resumed["resumed_from"] == "outputs/c"
    assert resumed["phase_results"][0] == first["phase_results"][0]
