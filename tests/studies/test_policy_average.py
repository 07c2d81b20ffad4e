"""Post-hoc actor weight averaging (nrnh_torchrl/studies/policy_average.py) over a real tiny run."""

import csv
import json

import pytest
import torch

from nrnh_torchrl.core.checkpoint import load_checkpoint
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.policy_io import resolve_checkpoint, restore_agent
from nrnh_torchrl.studies.policy_average import (
    ACTOR_PREFIX,
    average_checkpoints,
    average_states,
    in_training_evaluation,
    last_checkpoints,
    main,
)
from nrnh_torchrl.studies.retest import retest_report
from tests.conftest import TINY, compose_cfg


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """One SAC run with checkpoints and in-training evaluations at 100, 200 and 300 frames."""
    root = tmp_path_factory.mktemp("average")
    run(compose_cfg([*TINY, "logger=none", "eval.every_frames=100", "train.keep_checkpoints=10",
                     "env.params.max_steps=30", "eval.final_episodes=2"]), run_dir=root / "a")
    return root / "a"


def _actor(state):
    return {k: v for k, v in state["learner"]["loss"].items() if k.startswith(ACTOR_PREFIX)}


def test_the_actor_is_the_mean_and_everything_else_the_newest(trained, tmp_path):
    paths = last_checkpoints(trained, 100)
    assert [p.name for p in paths] == ["ckpt_0000000200.pt", "ckpt_0000000300.pt"]
    written = average_checkpoints(list(reversed(paths)), tmp_path / "avg")  # any order: the newest is by frames
    assert written == tmp_path / "avg" / "checkpoints" / "ckpt_0000000300.pt"
    old, new, avg = (load_checkpoint(p) for p in (*paths, written))
    assert avg["policy_average"]["frames"] == [200, 300]
    actor_old, actor_new = _actor(old), _actor(new)
    assert not all(torch.equal(actor_old[k], actor_new[k]) for k in actor_old)  # the policy moved in between
    for key, value in _actor(avg).items():
        torch.testing.assert_close(value, (actor_old[key] + actor_new[key]) / 2)
    for key, value in avg["learner"]["loss"].items():
        if not key.startswith(ACTOR_PREFIX):
            assert torch.equal(value, new["learner"]["loss"][key])
    assert avg["progress"] == new["progress"]
    torch.testing.assert_close(avg["obs_norm"], new["obs_norm"], rtol=0, atol=0)  # the newest statistics
    # what evaluate.py and the export tools restore is the averaged actor
    agent = restore_agent(resolve_checkpoint(tmp_path / "avg"), avg["config"]["env"], seed=0)
    try:
        restored = agent.parts.loss.actor_network_params.flatten_keys(".")
        for key, value in _actor(avg).items():
            assert torch.equal(restored[key.removeprefix(ACTOR_PREFIX)], value)
    finally:
        agent.env.close()


def test_one_checkpoint_reproduces_its_in_training_evaluation(trained):
    """The output's evaluation runs the episodes the training loop ran: bit for bit on an unchanged actor."""
    summary = json.loads((trained / "summary.json").read_text())
    logged = next(e for e in summary["eval_history"] if e["frames"] == 200)
    result = in_training_evaluation(resolve_checkpoint(trained / "checkpoints" / "ckpt_0000000200.pt"))
    assert {k: result[k] for k in ("n", "success_rate", "mean_return", "mean_length")} == \
        {k: logged[k] for k in ("n", "success_rate", "mean_return", "mean_length")}


def test_the_cli_writes_a_run_that_retest_takes(trained, tmp_path, capsys):
    out = tmp_path / "root" / "a"
    assert main([str(trained), "--last-frames", "200", "--out", str(out)]) == 0
    assert "averaged 3 checkpoints" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"] == 300 and summary["seed"] == 1 and len(summary["eval_history"]) == 1
    assert summary["policy_average"]["frames"] == [100, 200, 300]
    with open(retest_report(tmp_path / "root", episodes=2, workers=1,
                            extra=["env_params={max_steps:30}"])["csv"]) as fh:
        rows = list(csv.DictReader(fh))
    assert [(int(r["frames"]), r["final"], int(r["n"])) for r in rows] == [(300, "True", 2)]
    # the default output folder sits under the run's eval/, which a re-test of the run's parent skips
    assert main([str(trained), "--last-frames", "0"]) == 0
    assert (trained / "eval" / "averaged_last0" / "checkpoints" / "ckpt_0000000300.pt").is_file()


def test_bad_input_is_refused_by_name(trained, tmp_path, capsys):
    with pytest.raises(ConfigError, match="--last-frames -1: must be >= 0"):
        last_checkpoints(trained, -1)
    with pytest.raises(CheckpointError, match="no checkpoints in"):
        last_checkpoints(tmp_path, 100)
    state = load_checkpoint(trained / "checkpoints" / "ckpt_0000000300.pt")
    other = dict(state, config=dict(state["config"], seed=2))
    with pytest.raises(CheckpointError, match="different seed config"):
        average_states([other, state], ["b.pt", "a.pt"])
    loss = {k: v for k, v in state["learner"]["loss"].items() if not k.startswith(ACTOR_PREFIX)}
    no_actor = dict(state, learner=dict(state["learner"], loss=loss))
    with pytest.raises(ConfigError, match="needs an actor-critic algorithm: sac, td3, ddpg"):
        average_states([no_actor], ["q.pt"])
    files = [str(p) for p in last_checkpoints(trained, 100)]
    assert main(files) == 2
    assert "--out is required when averaging checkpoint files" in capsys.readouterr().err
    assert main([*files, str(tmp_path / "missing.pt"), "--out", str(tmp_path / "x")]) == 2
    assert "not checkpoint files:" in capsys.readouterr().err
