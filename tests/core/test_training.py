"""Each algorithm trains a few hundred frames end to end; summary, checkpoints and resume behave."""

import json

import pytest

from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from tests.conftest import compose_cfg

REQUIRED_EVAL = {"n", "success_rate", "success_ci", "collision_rate", "timeout_rate", "mean_return", "mean_length"}


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_algorithm_trains_and_writes_summary(algo, tiny, tmp_path):
    cfg = compose_cfg(tiny + [f"algo={algo}", "env=spherenav_stage1", "reward=spherenav_curriculum"])
    summary = run(cfg, run_dir=tmp_path)
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert on_disk == json.loads(json.dumps(summary))
    assert {"env", "algo", "seed", "frames", "episodes", "eval"} <= set(on_disk)
    assert REQUIRED_EVAL <= set(on_disk["eval"])
    assert on_disk["frames"] == 300 and on_disk["algo"] == algo and on_disk["env"] == "spherenav_stage1"
    assert on_disk["eval"]["n"] == 2
    lo, hi = on_disk["eval"]["success_ci"]
    assert 0.0 <= lo <= on_disk["eval"]["success_rate"] <= hi <= 1.0
    # learner really stepped: utd 1 on every batch once 100 random frames are stored (batches 100..300)
    assert on_disk["updates"] == 250
    assert CheckpointManager(tmp_path).list(), "no checkpoint written"
    # per-term episode sums reached the CSV logger
    logs = list((tmp_path / "logs").rglob("*.csv"))
    assert any(p.parent.name == "reward_terms" and p.stem == "progress" for p in logs), [str(p) for p in logs]


def test_resume_continues_frame_count(tiny, tmp_path):
    full = run(compose_cfg(tiny), run_dir=tmp_path)
    assert full["frames"] == 300
    mgr = CheckpointManager(tmp_path)
    assert [p.name for p in mgr.list()] == ["ckpt_0000000100.pt", "ckpt_0000000200.pt", "ckpt_0000000300.pt"]
    # make it look like a run killed after its 200-frame checkpoint
    mgr.path_for(300).unlink()
    (tmp_path / "summary.json").unlink()
    resumed = run(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["frames"] == 300 and resumed["run_dir"] == str(tmp_path)
    assert resumed["updates"] == full["updates"] == 250
    assert resumed["resumed_from"] == str(tmp_path)
    assert (tmp_path / "summary.json").is_file()
    assert resumed["checkpoints"] == full["checkpoints"]


def test_algorithm_refuses_discrete_action_space(tiny, tmp_path, monkeypatch):
    import nrnh_torchrl.algorithms.registry as reg

    monkeypatch.setattr(reg, "action_kind", lambda env: "discrete")
    with pytest.raises(ConfigError, match="algo='sac' cannot drive a discrete action space"):
        run(compose_cfg(tiny), run_dir=tmp_path)


def test_unknown_reward_term_is_a_config_error(tiny, tmp_path):
    cfg = compose_cfg(tiny + ["+reward.terms.bogus.weight=1.0"])
    with pytest.raises(ConfigError, match="bogus"):
        run(cfg, run_dir=tmp_path)


def test_same_seed_same_summary(tiny, tmp_path):
    a = run(compose_cfg(tiny + ["algo=td3", "seed=7"]), run_dir=tmp_path / "a")
    b = run(compose_cfg(tiny + ["algo=td3", "seed=7"]), run_dir=tmp_path / "b")
    c = run(compose_cfg(tiny + ["algo=td3", "seed=8"]), run_dir=tmp_path / "c")
    assert a["eval"] == b["eval"] and a["eval_history"] == b["eval_history"]
    assert a["eval_history"] != c["eval_history"]


def test_checkpoint_carries_everything_and_optional_replay(tiny, tmp_path):
    run(compose_cfg(tiny + ["train.save_replay_buffer=true", "train.total_frames=200"]), run_dir=tmp_path)
    path, state = CheckpointManager(tmp_path).latest_good()
    assert path.name == "ckpt_0000000200.pt"
    for key in ("learner", "obs_norm", "progress", "rng", "config", "replay"):
        assert key in state, key
    assert set(state["learner"]["optimizers"]) == {"actor", "critic", "alpha"}
    assert state["progress"]["frames"] == 200 and state["config"]["seed"] == 1

    from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer

    from nrnh_torchrl.core.checkpoint import expand_replay_state

    rb = TensorDictReplayBuffer(storage=LazyTensorStorage(5000))
    rb.load_state_dict(expand_replay_state(state["replay"], 5000))
    assert len(rb) == 200
    # only the 200 filled rows of the 5000 are saved
    assert state["replay"]["state"]["_storage"]["_storage"]["observation"].shape[0] == 200


def test_dqn_trains_on_the_car_env_and_sac_is_refused(tiny, tmp_path):
    car = [a for a in tiny if not a.startswith("env.params.max_steps")] + ["env=car_static_a", "reward=nrnh"]
    summary = run(compose_cfg(car + ["algo=dqn", "train.total_frames=150", "eval.episodes=1"]), run_dir=tmp_path / "d")
    assert summary["frames"] == 150 and summary["eval"]["n"] == 1 and summary["eval"]["mean_length"] <= 30
    with pytest.raises(ConfigError, match="algo='sac' cannot drive a discrete action space"):
        run(compose_cfg(car + ["algo=sac"]), run_dir=tmp_path / "s")


@pytest.mark.timeout(240)
@pytest.mark.parametrize("collector", ["train.collector=multi_async", "train.async_collection=true"])
def test_process_collectors_train_a_tiny_run(collector, tiny, tmp_path):
    """A process collector (and the older spelling of train.collector=async): batches come from worker processes;
    same frame and update counts as in-process collection."""
    cfg = compose_cfg(tiny + ["algo=td3", "env=spherenav_stage1", "reward=spherenav_curriculum", collector])
    summary = run(cfg, run_dir=tmp_path)
    assert summary["frames"] == 300 and summary["updates"] == 250
    assert summary["eval"]["n"] == 2
    assert CheckpointManager(tmp_path).list(), "no checkpoint written"


def test_critic_layer_norm_trains_and_its_checkpoint_restores(tiny, tmp_path):
    """algo.critic_layer_norm=true: the fast SAC path trains, and evaluation rebuilds the normed critic from the
    checkpoint's own config (a plain critic would not load its LayerNorm weights)."""
    import torch

    from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent

    cfg = compose_cfg(tiny + ["algo=sac", "algo.critic_layer_norm=true", "algo.fast_losses=true"])
    run(cfg, run_dir=tmp_path)
    ckpt = resolve_checkpoint(tmp_path)
    agent = restore_agent(ckpt, ckpt.config["env"], seed=0)
    try:
        norms = [m for m in agent.parts.loss.qvalue_network.modules() if isinstance(m, torch.nn.LayerNorm)]
        assert len(norms) == 2
        trained_scale = agent.parts.loss.qvalue_network_params.get(("module", "1", "weight"))
        assert not torch.equal(trained_scale, torch.ones_like(trained_scale))  # learnt, and loaded: not the init
    finally:
        agent.env.close()
