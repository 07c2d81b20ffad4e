"""Q-learning / SARSA updates, Deep SARSA's on-policy target and next-action carry, and all four methods
through the training pipeline on UR3 reach."""

import json

import numpy as np
import pytest
import torch
from tensordict import TensorDict
from torch import nn
from torchrl.data import OneHot
from torchrl.modules import QValueActor

from nrnh_torchrl.algorithms.deep_sarsa import NEXT_ACTION, DeepSarsaLoss, NextActionCarry
from nrnh_torchrl.core.checkpoint import CheckpointManager, load_checkpoint
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.core.tabular import EpsilonSchedule, TabularAgent, td_target
from tests.conftest import compose_cfg, run_train_subprocess

UR3 = ["env=ur3_reach", "reward=ur3", "logger=csv", "train.progress_bar=false"]


# ---------------------------------------------------------------- tabular updates
def test_q_learning_and_sarsa_targets_on_a_hand_checked_table():
    next_row = np.array([1.0, 3.0, 2.0])
    assert td_target("q_learning", next_row, 2, 0.5, False, 0.75) == pytest.approx(0.5 + 0.75 * 3.0)
    assert td_target("sarsa", next_row, 2, 0.5, False, 0.75) == pytest.approx(0.5 + 0.75 * 2.0)
    assert td_target("sarsa", next_row, 2, 0.5, True, 0.75) == pytest.approx(0.5)
    for method, expected in (("q_learning", 1.0 + 0.3 * (2.75 - 1.0)), ("sarsa", 1.0 + 0.3 * (2.0 - 1.0))):
        agent = TabularAgent(method, 3, alpha=0.3, gamma=0.75)
        agent.q[0] = np.array([1.0, 0.0, 0.0])
        agent.q[1] = next_row.copy()
        agent.update(0, 0, 0.5, 1, 2, terminated=False)
        assert agent.q[0][0] == pytest.approx(expected)
        assert agent.q[1].tolist() == next_row.tolist()  # only Q(s, a) moves


def test_unvisited_states_are_not_stored_and_ties_break_at_random():
    agent = TabularAgent("q_learning", 6, alpha=0.3, gamma=0.75)
    rng = np.random.default_rng(0)
    assert len({agent.greedy(5, rng) for _ in range(60)}) == 6 and agent.q == {}
    agent.update(5, 3, 1.0, 6, 0, terminated=True)
    assert set(agent.q) == {5} and agent.greedy(5) == 3


def test_epsilon_schedules():
    lin = EpsilonSchedule({"schedule": "linear", "start": 1.0, "end": 0.1, "decay_episodes": 10})
    assert [lin(e) for e in (0, 5, 10, 50)] == pytest.approx([1.0, 0.55, 0.1, 0.1])
    exp = EpsilonSchedule({"schedule": "exponential", "start": 0.5, "end": 0.01, "rate": 0.5})
    assert [exp(e) for e in (0, 1, 20)] == pytest.approx([0.5, 0.25, 0.01])
    with pytest.raises(ConfigError, match="'cosine' is not known; allowed: linear, exponential, constant"):
        EpsilonSchedule({"schedule": "cosine", "start": 1.0})


# ---------------------------------------------------------------- Deep SARSA
def _constant_q_actor(values):
    """Q(s, ·) = ``values`` for every s (zero weights), so targets can be checked by hand."""
    layer = nn.Linear(2, len(values))
    with torch.no_grad():
        layer.weight.zero_()
        layer.bias.copy_(torch.tensor(values))
    return QValueActor(layer, in_keys=["observation"], spec=OneHot(len(values)))


def _onehot(indices, n=3):
    return torch.nn.functional.one_hot(torch.tensor(indices), n)


def test_deep_sarsa_target_uses_the_next_action_taken_not_the_greedy_one():
    loss = DeepSarsaLoss(_constant_q_actor([1.0, 5.0, 2.0]), gamma=0.9)
    batch = TensorDict(
        {
            "observation": torch.zeros(2, 2),
            "action": _onehot([0, 0]),
            "next": {
                "observation": torch.zeros(2, 2),
                "action": _onehot([2, 2]),  # greedy would be 1 (Q = 5)
                "reward": torch.tensor([[0.5], [0.5]]),
                "terminated": torch.tensor([[False], [True]]),
                "done": torch.tensor([[False], [True]]),
            },
        },
        batch_size=[2],
    )
    # row 0: target 0.5 + 0.9 * Q(s', a'=2) = 2.3; row 1 is terminal: target 0.5; Q(s, a=0) = 1
    expected = ((1.0 - 2.3) ** 2 + (1.0 - 0.5) ** 2) / 2
    assert float(loss(batch)["loss"].detach()) == pytest.approx(expected)
    assert batch["next", "action"].argmax(-1).tolist() == [2, 2]  # the stored next action is left alone


def _stream(start, actions, done, terminated):
    n = len(actions)
    return TensorDict(
        {
            "observation": torch.arange(start, start + n, dtype=torch.float32).unsqueeze(-1),
            "action": _onehot(actions, 6),
            "next": {
                "done": torch.tensor(done).unsqueeze(-1),
                "terminated": torch.tensor(terminated).unsqueeze(-1),
                "reward": torch.zeros(n, 1),
            },
        },
        batch_size=[n],
    )


def test_next_action_carry_across_batches():
    carry = NextActionCarry()
    # frames 0-3: frame 1 ends the episode (terminated), frame 3 runs on into the next batch
    out1 = carry(_stream(0, [0, 1, 2, 3], [False, True, False, False], [False, True, False, False]))
    assert out1["observation"].squeeze(-1).tolist() == [0, 1, 2]
    assert out1[NEXT_ACTION].argmax(-1).tolist()[0::2] == [1, 3]
    # frames 4-5: frame 4 is cut by the time limit (no next action: dropped), frame 5 waits again
    out2 = carry(_stream(4, [4, 5], [True, False], [False, False]))
    assert out2["observation"].squeeze(-1).tolist() == [3]
    assert out2[NEXT_ACTION].argmax(-1).tolist() == [4]


# ---------------------------------------------------------------- through the pipeline
@pytest.mark.parametrize("algo", ["dqn", "deep_sarsa"])
def test_deep_value_methods_train_on_ur3(algo, tiny, tmp_path):
    extra = [f"algo={algo}", "algo.epsilon.anneal_frames=1000", "algo.target_update_interval=50"]
    cfg = compose_cfg(tiny + UR3 + extra)
    summary = run(cfg, run_dir=tmp_path)
    assert summary["frames"] == 300 and summary["updates"] > 0 and summary["eval"]["n"] == 2
    assert json.loads((tmp_path / "summary.json").read_text())["algo"] == algo
    state = load_checkpoint(CheckpointManager(tmp_path).list()[-1])
    # the annealed epsilon travels with the checkpoint: 1 - 0.95 * 300 / 1000
    assert float(state["extra_modules"]["egreedy"]["eps"]) == pytest.approx(0.715)


def test_tabular_runs_checkpoints_and_resumes(tmp_path):
    over = UR3 + ["algo=q_learning", "algo.episodes=6", "env.params.max_steps=30", "eval.episodes=1",
                  "eval.every_frames=50", "train.checkpoint_every_frames=50"]
    full = run(compose_cfg(over), run_dir=tmp_path)
    assert full["episodes"] == 6 and 6 <= full["frames"] <= 180 and full["updates"] == full["frames"]
    assert {"n", "success_rate", "mean_return"} <= set(full["eval"])
    mgr = CheckpointManager(tmp_path)
    ckpts = mgr.list()
    assert len(ckpts) >= 2
    final_q = load_checkpoint(ckpts[-1])["q_table"]
    assert len(final_q["states"]) == full["q_table_rows"] > 1
    ckpts[-1].unlink()
    resumed = run(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["frames"] == full["frames"] and resumed["episodes"] == 6
    again = load_checkpoint(mgr.list()[-1])["q_table"]
    assert np.array_equal(again["states"], final_q["states"]) and np.allclose(again["rows"], final_q["rows"])


def test_tabular_refuses_a_continuous_observation(tmp_path):
    cfg = compose_cfg(UR3 + ["algo=sarsa", "env.params.obs=position"])
    with pytest.raises(ConfigError, match="tabular methods need Discrete observation"):
        run(cfg, run_dir=tmp_path)


def test_train_py_runs_sarsa_with_no_extra_override(tmp_path):
    res = run_train_subprocess(["env=ur3_reach", "reward=ur3", "algo=sarsa", "algo.episodes=3", "logger=none",
                                "eval.episodes=1"], cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    (summary,) = tmp_path.glob("outputs/*/*/summary.json")
    data = json.loads(summary.read_text())
    assert data["algo"] == "sarsa" and data["episodes"] == 3
