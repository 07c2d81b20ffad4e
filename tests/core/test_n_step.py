"""n-step returns (``algo.n_step``): the stored transitions against a direct computation, their TD targets in the
fast and stock losses, the config checks, and a run that stores and resumes them."""

from __future__ import annotations

import shutil

import pytest
import torch
from omegaconf import OmegaConf
from tensordict import TensorDict

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.n_step import STEPS_KEY, NStepReturns
from tests.conftest import CONF, compose_cfg

GAMMA = 0.9


def _stream(length: int, seed: int) -> TensorDict:
    """Consecutive frames: observation i is i, its next observation i + 0.5; episodes end by collision or time limit."""
    g = torch.Generator().manual_seed(seed)
    terminated = torch.rand(length, 1, generator=g) < 0.08
    truncated = (torch.rand(length, 1, generator=g) < 0.05) & ~terminated
    terminated[-1] = truncated[-1] = False  # the stream stops mid-episode
    obs = torch.arange(length, dtype=torch.float32).unsqueeze(-1).expand(length, 3).clone()
    return TensorDict({
        "observation": obs,
        "action": torch.rand(length, 2, generator=g),
        "next": {"observation": obs + 0.5, "reward": torch.randn(length, 1, generator=g),
                 "done": terminated | truncated, "terminated": terminated},
    }, batch_size=[length])


def _reference(stream: TensorDict, n: int, cut_at_end: bool) -> list[tuple]:
    """(frame, discounted reward, next obs frame, terminated, steps) by direct loops over the stream."""
    length, out = stream.shape[0], []
    done, reward = stream["next", "done"].squeeze(-1), stream["next", "reward"].squeeze(-1)
    for t in range(length):
        total, k = 0.0, 0
        while True:
            total += GAMMA**k * float(reward[t + k])
            if bool(done[t + k]) or k == n - 1 or t + k == length - 1:
                break
            k += 1
        last = t + k
        if not (bool(done[last]) or k == n - 1) and not cut_at_end:
            continue  # the window is still open when the stream stops
        out.append((t, total, last, bool(stream["next", "terminated"][last]), k + 1))
    return out


def _rows(td: TensorDict) -> list[tuple]:
    return [(int(td["observation"][i, 0]), float(td["next", "reward"][i]), int(td["next", "observation"][i, 0] - 0.5),
             bool(td["next", "terminated"][i]), int(td[STEPS_KEY][i])) for i in range(td.shape[0])]


def _assert_rows(got: list[tuple], want: list[tuple]) -> None:
    assert [r[0] for r in got] == [r[0] for r in want]
    for g, w in zip(got, want, strict=True):
        assert g[2:] == w[2:], (g, w)
        assert g[1] == pytest.approx(w[1], abs=1e-5), (g, w)


@pytest.mark.parametrize("n", [2, 3, 5])
def test_batches_give_the_transitions_of_one_stream(n):
    """Split at arbitrary points, the stream gives the same n-step transitions as a direct computation, the last
    n-1 held back until flush cuts them."""
    stream = _stream(400, seed=n)
    acc = NStepReturns(n, GAMMA)
    cuts = [0, 1, 2, 37, 38, 120, 121, 250, 399, 400]
    parts = [acc(stream[a:b]) for a, b in zip(cuts, cuts[1:])]
    emitted = torch.cat([p for p in parts if p.numel()], 0)
    _assert_rows(_rows(emitted), _reference(stream, n, cut_at_end=False))
    assert acc.pending is not None and acc.pending.shape[0] <= n - 1
    flushed = acc.flush()
    _assert_rows(_rows(torch.cat([emitted, flushed], 0)), _reference(stream, n, cut_at_end=True))
    assert acc.pending is None and acc.flush() is None
    assert int(emitted[STEPS_KEY].max()) == n and int(emitted[STEPS_KEY].min()) == 1  # full and episode-cut windows


def test_windows_stop_at_episode_ends():
    """A collision ends the window without bootstrapping; a time-limit cut ends it and bootstraps."""
    reward = torch.tensor([[1.0], [2.0], [4.0], [8.0], [16.0], [32.0]])
    done = torch.tensor([[False], [True], [False], [False], [True], [False]])
    terminated = torch.tensor([[False], [True], [False], [False], [False], [False]])
    obs = torch.arange(6.0).unsqueeze(-1)
    td = TensorDict({"observation": obs, "action": obs.clone(),
                     "next": {"observation": obs + 0.5, "reward": reward, "done": done, "terminated": terminated}}, [6])
    out = NStepReturns(3, 0.5)(td)
    assert out["observation"].squeeze(-1).tolist() == [0, 1, 2, 3, 4]
    assert out["next", "reward"].squeeze(-1).tolist() == [1 + 0.5 * 2, 2, 4 + 0.5 * 8 + 0.25 * 16, 8 + 0.5 * 16, 16]
    assert out[STEPS_KEY].squeeze(-1).tolist() == [2, 1, 3, 2, 1]
    assert out["next", "terminated"].squeeze(-1).tolist() == [True, True, False, False, False]
    assert out["next", "done"].squeeze(-1).tolist() == [True, True, True, True, True]


def test_bad_n_and_batched_frames_are_refused():
    with pytest.raises(ValueError, match=r"n_step=0 is invalid; expected an integer >= 1"):
        NStepReturns(0, GAMMA)
    with pytest.raises(ValueError, match=r"one env's frames in order .* got \[4, 2\]"):
        NStepReturns(3, GAMMA)(_stream(8, 0).reshape(4, 2))


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_targets_discount_by_the_steps_in_both_losses(stage1_env, algo):
    """torchrl's loss and the fast loss agree on a batch of 1- to 3-step transitions, and the steps matter."""
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / f"{algo}.yaml"))
    cfg["hidden_sizes"], cfg["fast_losses"] = [32, 32], True
    parts = build_algorithm(cfg, stage1_env)
    g = torch.Generator().manual_seed(4)
    b = 64
    td = stage1_env.fake_tensordict().expand(b).clone()
    td["observation"] = torch.randn(td["observation"].shape, generator=g)
    td["next", "observation"] = torch.randn(td["observation"].shape, generator=g)
    td["action"] = torch.rand(td["action"].shape, generator=g) * 2 - 1
    td["next", "reward"] = torch.randn(b, 1, generator=g)
    td["next", "terminated"] = td["next", "done"] = (torch.arange(b) % 7 == 0).unsqueeze(-1)
    batch = td.select("observation", "action", "next")
    batch[STEPS_KEY] = (torch.arange(b) % 3 + 1).float().unsqueeze(-1)
    critic_key = "loss_value" if algo == "ddpg" else "loss_qvalue"
    results = {}
    for name, steps in (("n", batch), ("one", batch.exclude(STEPS_KEY))):
        torch.manual_seed(3)
        ref = parts.loss(steps.clone())[critic_key]
        torch.manual_seed(3)
        fast = parts.fast_losses(steps.clone(), {critic_key})[critic_key]
        torch.testing.assert_close(fast, ref)
        results[name] = float(fast.detach())
    assert results["n"] != pytest.approx(results["one"], rel=1e-4)


def test_n_step_config_errors(tiny, tmp_path):
    from nrnh_torchrl.core.pipeline import run

    with pytest.raises(ConfigError, match=r"algo.n_step=0 is invalid; expected an integer >= 1"):
        run(compose_cfg(tiny + ["algo.n_step=0"]), run_dir=tmp_path / "zero")
    car = [a for a in tiny if not a.startswith("env.params.max_steps")] + ["env=car_static_a", "reward=nrnh"]
    with pytest.raises(ConfigError, match=r"algo.n_step=3 .* algo='dqn' has none \(allowed: sac, td3, ddpg"):
        run(compose_cfg(car + ["algo=dqn", "+algo.n_step=3"]), run_dir=tmp_path / "dqn")


def test_a_run_stores_n_step_transitions_and_resumes_exactly(tiny, tmp_path):
    """n_step=3 through the training loop: the replay holds the steps, and exact resume still reproduces the run
    (the open windows are cut and stored at each checkpoint, where the episode ends)."""
    from nrnh_torchrl.core.checkpoint import CheckpointManager, expand_replay_state
    from nrnh_torchrl.core.pipeline import run

    args = [a for a in tiny if not a.startswith("logger")] + [
        "logger=none", "algo=td3", "algo.n_step=3", "train.save_replay_buffer=true", "++train.exact_resume=true"]
    full = run(compose_cfg(args), run_dir=tmp_path / "full")
    _, state = CheckpointManager(tmp_path / "full").latest_good()
    steps = expand_replay_state(state["replay"], 10**6)["_storage"]["_storage"][STEPS_KEY]
    filled = steps[: full["frames"]]
    assert set(filled.unique().tolist()) <= {1.0, 2.0, 3.0} and (filled == 3).float().mean() > 0.5
    assert state["n_step_pending"] is None  # the stream ended with the run: nothing held back
    first = torch.load(CheckpointManager(tmp_path / "full").list()[0], weights_only=False)
    assert first["n_step_pending"].shape[0] in (1, 2)  # mid-episode at 100 frames: its last frames were open
    shutil.copytree(tmp_path / "full" / "checkpoints", tmp_path / "cut" / "checkpoints")
    mgr = CheckpointManager(tmp_path / "cut")
    for path in mgr.list()[1:]:
        path.unlink()
    resumed = run(compose_cfg([f"resume={tmp_path / 'cut'}"]))
    keys = ("frames", "episodes", "updates", "eval", "eval_history")
    assert {k: resumed[k] for k in keys} == {k: full[k] for k in keys}


def test_the_replay_sampler_hands_the_steps_to_the_loss():
    from nrnh_torchrl.core.offpolicy import make_replay, uniform_sampler

    replay = make_replay({"buffer_size": 100, "batch_size": 16})
    replay.extend(NStepReturns(3, GAMMA)(_stream(60, seed=1)))
    batch = uniform_sampler(replay)()
    assert batch[STEPS_KEY].shape == (16, 1) and set(batch[STEPS_KEY].unique().tolist()) <= {1.0, 2.0, 3.0}
