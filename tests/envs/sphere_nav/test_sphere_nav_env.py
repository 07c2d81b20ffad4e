"""SphereNavEnv behaviour: spaces, termination, ground contact, seeding, info, errors, check_env."""

import math
import subprocess
import sys

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest
from gymnasium.utils.env_checker import check_env

import envs  # noqa: F401  (registers SphereNav-v0)
from envs import SphereNavEnv
from envs.sphere_nav.env import HIT_BOX, HIT_CYLINDER, HIT_GROUND, HIT_WALL, LIDAR_RATE_CLIP

ZERO = np.zeros(2, dtype=np.float32)
INFO_KEYS = {
    "goal_distance",
    "min_lidar",
    "hit",
    "position",
    "success",
    "collision",
    "timeout",
    "reward_terms",
    "episode_reward_terms",
}


@pytest.fixture
def make():
    made = []

    def _make(**kw):
        env = SphereNavEnv(**kw)
        made.append(env)
        return env

    yield _make
    for env in made:
        env.close()


def run(env, action, steps):
    """Step with a constant action until the episode ends; returns (steps taken, return, last info)."""
    total = 0.0
    for t in range(1, steps + 1):
        _, r, terminated, truncated, info = env.step(np.asarray(action, dtype=np.float32))
        total += r
        if terminated or truncated:
            return t, total, info
    return steps, total, info


@pytest.mark.filterwarnings("ignore:.*Box observation space (minimum|maximum) value")
@pytest.mark.parametrize("preset", ["stage1", "stage6", "baseline", "controlled_dynamic"])
def test_check_env(make, preset):
    check_env(make(preset=preset).unwrapped, skip_render_check=True)


def test_spaces_and_defaults(make):
    env = make()
    assert env.observation_space.shape == (31,) and env.observation_space.dtype == np.float32
    assert env.action_space.shape == (2,) and env.action_space.low.tolist() == [-1, -1]
    assert env.observation_space.high[:24].tolist() == [10.0] * 24
    assert make(preset="baseline").observation_space.shape == (28,)
    assert make(preset="final").observation_space.shape == (31,)
    assert make(stage=6).config.lidar_range_m == pytest.approx(17.5)


def test_registered_and_made_by_id():
    env = gym.make("SphereNav-v0", preset="stage2", n_dynamic=3)
    assert env.unwrapped.config.arena_size == 20.0 and env.unwrapped.config.n_dynamic == 3
    env.close()


def test_stage_row_and_precedence(make):
    cfg = make(stage=4).config
    assert (cfg.arena_size, cfg.n_static, cfg.n_dynamic, cfg.dynamic_speed_scale) == (40.0, 3, 3, 1.0)
    assert cfg.goal_xy == (32.0, 32.0) and cfg.start_high_m == 6.0
    assert make(stage=4, arena_size=25.0).config.arena_size == 25.0
    assert make(preset="stage6", stage=2).config.arena_size == 20.0


def test_info_keys_are_the_same_at_reset_and_step(make):
    env = make(preset="stage1")
    _, info0 = env.reset(seed=0)
    _, reward, *_, info1 = env.step(ZERO)
    assert set(info0) == set(info1) == INFO_KEYS
    k = len(env.reward_term_names)
    for info in (info0, info1):
        assert info["reward_terms"].shape == info["episode_reward_terms"].shape == (k,)
        assert info["reward_terms"].dtype == np.float32 and info["position"].dtype == np.float32
        assert isinstance(info["hit"], int) and isinstance(info["goal_distance"], float)
    assert not info0["reward_terms"].any()
    assert float(info1["reward_terms"].sum()) == pytest.approx(reward, abs=1e-4)


def test_episode_sums_add_up(make):
    env = make(preset="stage1")
    env.reset(seed=3)
    total = np.zeros(len(env.reward_term_names))
    for _ in range(30):
        *_, info = env.step(np.array([0.5, 0.5], dtype=np.float32))
        total += info["reward_terms"]
    np.testing.assert_allclose(info["episode_reward_terms"], total, rtol=1e-4, atol=1e-4)


def test_ground_is_not_a_collision_by_default(make):
    env = make(preset="stage1", n_static=0, n_dynamic=0)
    env.reset(seed=0)
    steps, _, info = run(env, ZERO, 200)
    assert steps == 200 and not info["collision"] and info["hit"] == 0


def test_legacy_ground_contact_reproduces_table_9(make):
    env = make(preset="baseline", legacy_ground_contact_collision=True)
    env.reset(seed=0)
    steps, ret, info = run(env, ZERO, 500)
    assert steps == 50 and info["collision"] and info["hit"] == HIT_GROUND
    assert ret == pytest.approx(50 * (-0.1 * math.sqrt(18)) - 100, abs=2.0)


def test_baseline_without_the_bug_lands_and_continues(make):
    env = make(preset="baseline")
    env.reset(seed=0)
    steps, _, info = run(env, ZERO, 120)
    assert steps == 120 and not info["collision"]
    z = p.getBasePositionAndOrientation(env.robot_body, physicsClientId=env.physics_client_id)[0][2]
    assert z == pytest.approx(0.25, abs=0.01)


def test_wall_collision(make):
    env = make(n_static=0, n_dynamic=0, start=(1.5, 5.0), goal=(8.0, 8.0))
    env.reset(seed=0)
    steps, _, info = run(env, (-1.0, 0.0), 400)
    assert info["collision"] and info["hit"] == HIT_WALL and not info["success"]
    assert info["reward_terms"][env.reward_term_names.index("terminal")] == -180.0


def test_box_collision(make):
    env = make(n_static=1, n_dynamic=0, start=(1.0, 1.0), layout_seed=3)
    env.reset(seed=0)
    box = env.layout.boxes[0]
    direction = np.subtract(box.center, (1.0, 1.0))
    _, _, info = run(env, direction / np.abs(direction).max(), 600)
    assert info["hit"] == HIT_BOX


def test_cylinder_collision(make):
    env = make(n_static=0, n_dynamic=1, start=(1.0, 1.0), layout_seed=2, omega_range=(0.0, 0.0))
    env.reset(seed=0)
    target = env.layout.motion.positions()[0]
    direction = np.subtract(target, (1.0, 1.0))
    _, _, info = run(env, direction / np.abs(direction).max(), 600)
    assert info["hit"] == HIT_CYLINDER


def test_lidar_rate_is_the_clipped_range_change_per_second(make):
    """Zero after reset; then (scan - previous scan) / dt, clipped; a moving cylinder shows up, a still one not."""
    features = ("lidar", "lidar_rate", "goal_dist")
    still = make(n_static=0, n_dynamic=1, start=(2.0, 2.0), layout_seed=2, omega_range=(0.0, 0.0), observation=features)
    moving = make(n_static=0, n_dynamic=1, start=(2.0, 2.0), layout_seed=2, observation=features)
    assert moving.observation_space.shape == (49,)
    assert moving.observation_space.high[24:48].tolist() == [LIDAR_RATE_CLIP] * 24
    for env in (still, moving):
        obs, _ = env.reset(seed=0)
        assert not obs[24:48].any()
        previous, largest = obs[:24].copy(), 0.0
        for _ in range(40):
            obs, *_ = env.step(ZERO)
            expected = np.clip((obs[:24] - previous) / (env.config.substeps / 240), -LIDAR_RATE_CLIP, LIDAR_RATE_CLIP)
            np.testing.assert_allclose(obs[24:48], expected, atol=2e-3)
            previous, largest = obs[:24].copy(), max(largest, float(np.abs(obs[24:48]).max()))
        # the robot rests on the floor either way; only the cylinder's motion moves a range
        assert largest < 1e-3 if env is still else largest > 0.05


def test_success_and_timeout(make):
    env = make(n_static=0, n_dynamic=0, start=(5.0, 5.0), goal=(5.3, 5.0))
    env.reset(seed=0)
    _, _, terminated, truncated, info = env.step(ZERO)
    assert terminated and not truncated and info["success"] and not info["collision"]
    assert info["reward_terms"][env.reward_term_names.index("terminal")] == 220.0
    env = make(n_static=0, n_dynamic=0, max_steps=5)
    env.reset(seed=0)
    steps, _, info = run(env, ZERO, 10)
    assert steps == 5 and info["timeout"] and not info["success"] and not info["collision"]


def trajectory(env, seed, steps=40):
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, size=(steps, 2)).astype(np.float32)
    out = [obs]
    for a in actions:
        obs, _, terminated, truncated, _ = env.step(a)
        out.append(obs)
        if terminated or truncated:
            break
    return np.array(out)


def test_same_seed_same_episode_different_seed_different(make):
    a, b = make(preset="stage6"), make(preset="stage6")
    ta, tb = trajectory(a, 11), trajectory(b, 11)
    assert a.layout.boxes == b.layout.boxes and a.layout.cylinders == b.layout.cylinders
    np.testing.assert_array_equal(a.layout.motion.positions(), b.layout.motion.positions())
    np.testing.assert_array_equal(ta, tb)
    np.testing.assert_array_equal(ta, trajectory(a, 11))  # the same env replays after pooled reuse
    assert not np.array_equal(ta[0], trajectory(b, 12)[0])
    assert a.layout.boxes != b.layout.boxes


def test_layout_seed_fixes_the_layout_but_not_the_start(make):
    env = make(preset="controlled_static")
    _, info1 = env.reset(seed=1)
    boxes = env.layout.boxes
    _, info2 = env.reset(seed=2)
    assert env.layout.boxes == boxes
    assert not np.array_equal(info1["position"], info2["position"])


def test_bodies_are_reused_not_recreated(make):
    env = make(preset="controlled_dynamic")
    env.reset(seed=0)
    bodies = p.getNumBodies(physicsClientId=env.physics_client_id)
    for seed in range(1, 20):
        env.reset(seed=seed)
    assert p.getNumBodies(physicsClientId=env.physics_client_id) == bodies


def test_force_shield_scales_the_push_near_obstacles(make):
    kw = dict(n_static=0, n_dynamic=0, start=(5.0, 0.6), goal=(8.0, 8.0))
    moved = {}
    for shield in (False, True):
        env = make(force_shield=shield, **kw)
        env.reset(seed=0)
        env.step(np.array([1.0, 0.0], dtype=np.float32))
        *_, info = env.step(np.array([1.0, 0.0], dtype=np.float32))
        moved[shield] = info["position"][0] - 5.0
    assert 0.0 < moved[True] < 0.5 * moved[False]


def test_render_rgb_array(make):
    env = make(preset="stage1", render_mode="rgb_array")
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (320, 320, 3) and image.dtype == np.uint8 and image.std() > 0
    assert make().render() is None


def test_close_is_idempotent():
    env = SphereNavEnv()
    cid = env.physics_client_id
    env.close()
    env.close()
    assert not p.isConnected(physicsClientId=cid)


@pytest.mark.parametrize(
    "action, match",
    [
        ([np.nan, 0.1], r"action contains non-finite values: \[nan, 0.1"),
        ([np.inf, 0.0], "non-finite"),
        ([1.5, 0.0], r"action \[1.5, 0.0\] is outside the action space bounds \[-1, 1\]"),
        ([0.0, -1.01], "outside the action space"),
        ([0.1, 0.2, 0.3], r"shape \(3,\)"),
        ("left", "invalid"),
    ],
)
def test_bad_actions(make, action, match):
    env = make(preset="stage1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)


def test_actions_within_tolerance_are_accepted(make):
    env = make(preset="stage1")
    env.reset(seed=0)
    env.step(np.array([1.0 + 1e-7, -1.0 - 1e-7]))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(lidar_rays=0), "lidar_rays=0 is invalid; allowed: an integer >= 1"),
        (dict(preset="stage9"), "preset='stage9' is invalid; allowed: baseline, refined"),
        (dict(stage=7), "stage=7 is invalid; allowed: 1, 2, 3, 4, 5, 6"),
        (dict(arena_size=-1.0), "arena_size=-1.0 is invalid"),
        (dict(box_half_extent_range=(-0.5, 1.0)), "box_half_extent_range"),
        (dict(static_clearance=-2.0), "static_clearance=-2.0"),
        (dict(observation=("lidar", "heading")), "unknown observation feature 'heading'; allowed: lidar"),
        (dict(reward={"speed": {"weight": 1.0}}), "unknown reward term 'speed'"),
        (dict(reward="fancy"), "reward='fancy' is invalid"),
        (dict(n_dynamc=3), r"unknown SphereNav argument\(s\) \['n_dynamc'\]; allowed: preset, stage"),
        (dict(render_mode="human"), "render_mode='human' is invalid"),
        (dict(goal=(12.0, 1.0)), "inside the arena"),
        (dict(start_low=2.0, start_high=1.0), "start_low < start_high"),
        (dict(legacy_lidar_fraction="yes"), "true or false"),
        (dict(spawn_height=0.1), "spawn_height=0.1"),
    ],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SphereNavEnv(**kwargs)


def test_reward_mapping_and_variants(make):
    env = make(reward={"time": {"weight": 0.5}})
    env.reset(seed=0)
    _, reward, *_ = env.step(ZERO)
    assert env.reward_term_names == ("time",) and reward == pytest.approx(-0.5)
    assert make(preset="baseline").reward_term_names == ("distance", "terminal")
    assert make(preset="stage1", reward="spherenav_final").reward_term_names[0] == "progress"
    assert make(reward={}).reward_term_names == ()


def test_envs_never_import_torch():
    code = "import sys, envs, envs.sphere_nav.env; sys.exit('torch' in sys.modules or 'torchrl' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], capture_output=True).returncode == 0
