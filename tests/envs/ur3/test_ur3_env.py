"""UR3 reach env: URDF against the DH model, IK moves, unreachable moves, reward eqs. 9-11, A_search, specs."""

import json

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest
from gymnasium.utils.env_checker import check_env
from torchrl.envs.utils import check_env_specs

import envs  # noqa: F401  (registers UR3Reach-v0)
from envs.ur3.kinematics import DHChain
from envs.ur3.reach import DIRECTIONS, URDF, UR3ReachEnv
from envs.ur3.reward import StepOutcome, UR3Reward
from nrnh_torchrl.core.envs import make_env

START = np.array([0.325, 0.0, 0.27])


@pytest.fixture
def make():
    made = []

    def factory(**kw):
        env = UR3ReachEnv(**kw)
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()


def test_urdf_matches_dh_forward_kinematics():
    chain, rng = DHChain(), np.random.default_rng(0)
    cid = p.connect(p.DIRECT)
    try:
        arm = p.loadURDF(str(URDF), useFixedBase=True, physicsClientId=cid)
        for _ in range(20):
            q = rng.uniform(-np.pi, np.pi, 6)
            for j, angle in enumerate(q):
                p.resetJointState(arm, j, angle, physicsClientId=cid)
            state = p.getLinkState(arm, 6, computeForwardKinematics=True, physicsClientId=cid)
            pose = chain.fk(q)
            assert np.allclose(state[4], pose[:3, 3], atol=1e-5)
            assert np.allclose(np.reshape(p.getMatrixFromQuaternion(state[5]), (3, 3)), pose[:3, :3], atol=1e-5)
    finally:
        p.disconnect(physicsClientId=cid)


@pytest.mark.parametrize("action", range(6))
def test_each_move_lands_within_a_millimetre(make, action):
    env = make()
    env.reset(seed=0)
    before = env.tcp_position()
    for k in range(1, 4):
        _, _, terminated, _, info = env.step(action)
        assert not terminated and not info["unreachable"]
        assert np.linalg.norm(info["tcp"] - (before + k * 0.005 * DIRECTIONS[action])) < 1e-3
    # the tool keeps pointing down
    assert np.allclose(env.chain.fk(env._q)[:3, 2], [0, 0, -1], atol=1e-4)


def test_unreachable_move_is_reported_and_the_tcp_stays(make):
    # a safe box reaching far beyond the UR3's ~0.5 m radius, so +X eventually has no IK solution
    env = make(search_centre=[0.5, 0.0, 0.17], search_size=[0.8, 0.6, 0.3], target_centre=[0.325, 0, 0.095],
               max_steps=200)
    env.reset(seed=0)
    for _ in range(100):
        before = env.tcp_position()
        _, _, terminated, truncated, info = env.step(0)
        if info["unreachable"]:
            break
    assert info["unreachable"], "the arm never reached its limit"
    assert not terminated and not truncated
    assert np.allclose(info["tcp"], before, atol=1e-9)
    _, _, _, _, info = env.step(1)  # the way back is fine
    assert not info["unreachable"] and np.linalg.norm(info["tcp"] - before) == pytest.approx(0.005, abs=1e-3)


def test_reward_terms_on_crafted_distances():
    reward = UR3Reward()
    r, terms = reward(StepOutcome(0.10, 0.09, 0.20, False, False))
    assert terms == {"progress": pytest.approx(0.05), "reach_bonus": 0.0, "out_of_bounds": 0.0, "unreachable": 0.0}
    assert r == pytest.approx(0.05)
    r, _ = reward(StepOutcome(0.015, 0.009, 0.20, False, False))  # δ = 4.5 % <= 5 %
    assert r == pytest.approx(0.006 / 0.2 + 0.25)
    r, _ = reward(StepOutcome(0.010, 0.0101, 0.20, False, False))  # δ = 5.05 %: moving away, no bonus
    assert r == pytest.approx(-0.0001 / 0.2)
    penal = UR3Reward({"progress": {"weight": 1.0}, "out_of_bounds": {"weight": 2.0}})
    assert penal(StepOutcome(0.1, 0.1, 0.2, True, False))[0] == pytest.approx(-2.0)


def test_env_reward_follows_eqs_9_to_11(make):
    env = make(target=(START + [0.010, 0.0, 0.0]).tolist())
    env.reset(seed=0)
    _, r1, _, _, info1 = env.step(0)  # halfway: progress 0.5, δ 50 %
    assert r1 == pytest.approx(0.5, abs=1e-3) and info1["delta_pct"] == pytest.approx(50.0, abs=0.1)
    assert not info1["success"]
    _, r2, terminated, _, info2 = env.step(0)  # on the target: progress 0.5 + R_s 0.25
    assert r2 == pytest.approx(0.75, abs=1e-3) and info2["success"] and not terminated
    _, r3, _, _, _ = env.step(1)  # one step back: -0.5, δ 50 %
    assert r3 == pytest.approx(-0.5, abs=1e-3)
    assert info2["episode_reward_terms"].tolist() == pytest.approx([1.0, 1.0, 0.0, 0.0], abs=1e-3)


def test_terminate_on_reach(make):
    env = make(target=(START + [0.0, 0.0, -0.005]).tolist(), terminate_on_reach=True)
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(5)
    assert terminated and not truncated and info["success"]


def test_leaving_a_search_ends_the_episode(make):
    env = make(search_centre=START.tolist(), search_size=[0.02, 0.02, 0.02], target_centre=START.tolist(),
               target_size=[0.01, 0.01, 0.01])
    env.reset(seed=0)
    for _ in range(2):  # +Y up to the box face, 10 mm away: still inside
        _, _, terminated, _, info = env.step(2)
        assert not terminated and not info["out_of_bounds"]
    _, _, terminated, truncated, info = env.step(2)
    assert terminated and not truncated
    assert info["out_of_bounds"] and info["collision"] and not info["success"]


def test_episode_is_truncated_at_max_steps(make):
    env = make(max_steps=4)
    env.reset(seed=0)
    flags = [env.step(a)[3] for a in (0, 1, 0, 1)]
    assert flags == [False, False, False, True]


def test_cell_observation_indexes_the_lattice(make):
    env = make(obs="cell")
    obs, _ = env.reset(seed=0)
    assert obs == env.lattice.index(START)
    seen = {obs}
    for a in (0, 2, 4, 1):
        obs, *_ = env.step(a)
        seen.add(obs)
    assert len(seen) == 5  # +X, +Y, +Z, -X: five distinct cells
    assert np.allclose(env.lattice.point(obs), START + [0, 0.005, 0.005], atol=1e-9)


def test_fixed_target_is_shared_by_envs_with_different_seeds(make):
    a, b = make(), make(target_seed=3)
    a.reset(seed=1)
    c = make()
    c.reset(seed=999)
    assert np.allclose(a.target, c.target) and not np.allclose(a.target, b.target)
    assert a.target_box.contains(a.target)


def test_per_episode_targets_vary(make):
    env = make(target_mode="per_episode")
    env.reset(seed=0)
    first = env.target.copy()
    env.reset()
    assert not np.allclose(first, env.target)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"obs": "pixels"}, "obs='pixels' is invalid; allowed: position, cell"),
        ({"position_obs": "polar"}, "allowed: relative, absolute, both"),
        ({"obs": "cell", "target_mode": "per_episode"}, "needs target_mode='fixed'"),
        ({"reward": {"bogus": {"weight": 1.0}}}, "'bogus' is not known; allowed: progress"),
        ({"step_size": 0}, "step_size=0 is invalid"),
        ({"start": [2.0, 0.0, 0.2]}, "start=.* inside A_search"),
        ({"target_size": [1.0, 1.0, 1.0]}, "must lie inside"),
    ],
)
def test_bad_arguments_name_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        UR3ReachEnv(**kwargs)


def test_episode_log_records_paths(make, tmp_path):
    env = make(max_steps=3, episode_log=str(tmp_path / "ep_{seed}.jsonl"))
    env.reset(seed=7)
    for a in (0, 0, 0):
        env.step(a)
    rec = json.loads((tmp_path / "ep_7.jsonl").read_text().splitlines()[0])
    assert rec["episode"] == 1 and rec["steps"] == 3 and len(rec["path"]) == 4 and len(rec["delta_pct"]) == 4
    assert np.allclose(rec["path"][-1], START + [0.015, 0, 0], atol=1e-4)
    assert rec["delta_pct"][0] == pytest.approx(100.0)


@pytest.mark.parametrize("kw", [{}, {"obs": "cell"}, {"position_obs": "both"}])
def test_gymnasium_check_env(kw):
    env = gym.make("UR3Reach-v0", disable_env_checker=True, **kw)
    try:
        check_env(env.unwrapped)
    finally:
        env.close()


@pytest.mark.parametrize("obs", ["position", "cell"])
def test_torchrl_check_env_specs(obs):
    env_cfg = {"name": "ur3_reach", "id": "UR3Reach-v0", "params": {"obs": obs}}
    env = make_env(env_cfg, {"name": "ur3", "terms": None}, seed=0, obs_norm={"enabled": obs == "position"})
    try:
        check_env_specs(env)
        assert env.action_spec.domain == "discrete" and env.action_spec.shape[-1] == 6
    finally:
        env.close()
