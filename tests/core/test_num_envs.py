"""``train.num_envs=N``: N training envs stepped as one batched env, with the update-to-data ratio per frame kept."""

from __future__ import annotations

import pytest
import torch

from nrnh_torchrl.core.config_check import check_config
from nrnh_torchrl.core.envs import UnbatchedView, gym_envs, make_env
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from tests.conftest import TINY, compose_cfg

QUIET = [a for a in TINY if not a.startswith("logger")] + ["logger=none"]
STAGE1 = {"name": "spherenav_stage1", "id": "SphereNav-v0", "params": {"preset": "stage1"}}


def test_the_batched_env_steps_distinct_copies_under_one_normaliser():
    env = make_env(STAGE1, None, 4, {"enabled": True}, num_envs=3)
    try:
        assert env.batch_size == torch.Size([3])
        td = env.rollout(5)
        assert td.shape == (3, 5)
        first = td["observation"][:, 0]
        assert not torch.equal(first[0], first[1]) and not torch.equal(first[1], first[2])  # own seeds
        assert len({id(e) for e in gym_envs(env)}) == 3
        view = UnbatchedView(env)
        assert view.action_spec.shape == (2,) and view.fake_tensordict().batch_size == torch.Size([])
    finally:
        env.close()


def test_a_run_with_two_envs_keeps_frames_and_updates_per_frame(tmp_path):
    one = run(compose_cfg(QUIET + ["train.total_frames=400"]), run_dir=tmp_path / "one")
    two = run(compose_cfg(QUIET + ["train.total_frames=400", "train.num_envs=2"]), run_dir=tmp_path / "two")
    assert two["frames"] == one["frames"] == 400
    assert two["updates"] == one["updates"]  # the same update-to-data ratio per frame
    assert two["episodes"] >= 1 and two["eval"]["n"] == one["eval"]["n"]


def test_two_envs_resume_exactly(tmp_path):
    args = QUIET + ["train.total_frames=400", "train.num_envs=2", "train.save_replay_buffer=true",
                    "++train.exact_resume=true", "train.checkpoint_every_frames=200"]
    whole = run(compose_cfg(args), run_dir=tmp_path / "whole")
    run(compose_cfg(args), run_dir=tmp_path / "cut")
    last = sorted((tmp_path / "cut" / "checkpoints").glob("ckpt_*.pt"))[-1]
    last.unlink()
    last.with_name(last.name + ".sha256").unlink()
    (tmp_path / "cut" / "summary.json").unlink()
    resumed = run(compose_cfg([f"resume={tmp_path / 'cut'}"]))
    for key in ("frames", "episodes", "updates", "eval", "eval_history"):
        assert resumed[key] == whole[key], key


@pytest.mark.parametrize(("overrides", "message"), [
    (["train.num_envs=0"], "train.num_envs=0 is invalid; expected an integer >= 1"),
    (["train.num_envs=3", "train.frames_per_batch=50"], "train.frames_per_batch=50 is not a multiple of "
                                                        "train.num_envs=3"),
    (["train.num_envs=2", "algo.n_step=3"], "train.num_envs=2 cannot be combined with algo.n_step=3"),
    (["train.num_envs=2", "train.async_collection=true"], "cannot be combined with train.collector='async'"),
])
def test_bad_num_envs_is_one_line(overrides, message):
    from omegaconf import OmegaConf

    cfg = OmegaConf.to_container(compose_cfg(QUIET + ["env=spherenav_stage1", "algo=sac", *overrides]), resolve=True)
    with pytest.raises(ConfigError) as err:
        check_config(cfg)
    assert message in str(err.value)


def _short_stage1(max_steps: int) -> dict:
    return {**STAGE1, "params": {"preset": "stage1", "max_steps": max_steps}}


def test_copy_k_of_the_batched_env_is_the_single_env_seeded_seed_plus_k():
    """Lockstep copies: each copy's steps, rewards and episode ends, across its resets, are those of one env."""
    seed, n, steps = 7, 3, 60
    torch.manual_seed(0)
    actions = torch.rand(steps, n, 2) * 2 - 1
    batched = make_env(_short_stage1(25), None, seed, None, num_envs=n)
    singles = [make_env(_short_stage1(25), None, seed + k, None) for k in range(n)]
    try:
        td, tds = batched.reset(), [env.reset() for env in singles]
        ends = 0
        for t in range(steps):
            td["action"] = actions[t]
            out, td = batched.step_and_maybe_reset(td)
            for k, env in enumerate(singles):
                tds[k]["action"] = actions[t, k]
                one, tds[k] = env.step_and_maybe_reset(tds[k])
                for key in ("observation", "reward", "done", "truncated", "step_count"):
                    assert torch.equal(out["next", key][k], one["next", key]), (t, k, key)
                assert torch.equal(td["observation"][k], tds[k]["observation"]), (t, k)
            ends += int(out["next", "done"].sum())
        assert ends >= n * 2  # every copy crossed episode ends, reset on its own
    finally:
        batched.close()
        for env in singles:
            env.close()


@pytest.mark.parametrize("decay", [0.9999, 1.0])
def test_the_batched_lean_norm_is_vecnormv2_bit_for_bit(decay):
    from nrnh_torchrl.core.envs import obs_normalizer
    from nrnh_torchrl.core.running_norm import LeanVecNorm

    norm = {"enabled": True, "decay": decay, "replay": "raw"}
    lean, stock = (make_env(_short_stage1(30), None, 3, norm, num_envs=2, lean_norm=flag) for flag in (True, False))
    assert type(obs_normalizer(lean)) is LeanVecNorm and type(obs_normalizer(stock)) is not LeanVecNorm
    try:
        torch.manual_seed(1)
        actions = torch.rand(80, 2, 2) * 2 - 1
        seen = []
        for env in (lean, stock):
            td, obs = env.reset(), []
            for a in actions:
                td["action"] = a
                out, td = env.step_and_maybe_reset(td)
                obs.append(out["next", "observation"].clone())
            seen.append(torch.stack(obs))
        finite = torch.isfinite(seen[1])
        assert finite.float().mean() > 0.9 and torch.equal(seen[0][finite], seen[1][finite])
        a, b = obs_normalizer(lean), obs_normalizer(stock)
        for stat in ("_loc", "_var", "_count"):
            assert torch.equal(getattr(a, stat).get("observation"), getattr(b, stat).get("observation")), stat
    finally:
        lean.close()
        stock.close()
