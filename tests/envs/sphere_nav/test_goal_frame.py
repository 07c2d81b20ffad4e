"""SphereNav ``frame=goal``: the observation and the action turned so +x points at the goal."""

import math

import numpy as np
import pytest

from envs import SphereNavEnv
from nrnh_torchrl.core.errors import CheckpointError
from tests.conftest import compose_cfg

FEATURES = ("lidar", "goal_rel", "velocity", "goal_dir", "goal_dist")


@pytest.fixture
def pair():
    """The same scene in both frames; start (2, 2), goal (8, 8): the goal bears 45°, three rays of 15°."""
    made = [SphereNavEnv(start=(2.0, 2.0), goal=(8.0, 8.0), layout_seed=4, frame=f, observation=FEATURES)
            for f in ("world", "goal")]
    yield made
    for env in made:
        env.close()


def test_goal_frame_observation_is_the_world_observation_turned(pair):
    world, goal = pair
    ow, _ = world.reset(seed=1)
    og, _ = goal.reset(seed=1)
    # ray k of the goal frame is ray k + 3 of the world frame
    np.testing.assert_allclose(og[:24], np.roll(ow[:24], -3), atol=1e-4)
    d = math.hypot(6.0, 6.0)
    np.testing.assert_allclose(og[24:26], [d, 0.0], atol=1e-5)
    np.testing.assert_allclose(og[28:31], [1.0, 0.0, d], atol=1e-5)
    for _ in range(30):
        og, *_ = goal.step(np.array([1.0, 0.0], dtype=np.float32))
    # the world velocity turned by minus the bearing the goal frame observed
    ux, uy = goal._heading
    vx, vy = goal._state.velocity_x, goal._state.velocity_y
    np.testing.assert_allclose(og[26:28], [vx * ux + vy * uy, vy * ux - vx * uy], atol=1e-5)
    assert math.hypot(*og[26:28]) == pytest.approx(math.hypot(vx, vy), abs=1e-5)
    assert abs(og[27]) < 0.05 * abs(og[26])  # pushing along the goal direction moves along it


def test_goal_frame_action_is_turned_back_to_world_axes(pair):
    """(1, 0) in the goal frame is the world push along the goal bearing: the same trajectory and rewards."""
    world, goal = pair
    world.reset(seed=2)
    goal.reset(seed=2)
    for _ in range(60):
        bearing = np.array([world._state.goal_dir_x, world._state.goal_dir_y], dtype=np.float32)
        _, rw, *_ = world.step(bearing)
        _, rg, *_ = goal.step(np.array([1.0, 0.0], dtype=np.float32))
        assert rg == pytest.approx(rw, abs=1e-6)
    assert goal._position == pytest.approx(world._position, abs=1e-6)


def test_goal_frame_action_is_clipped_per_world_axis(pair):
    _, goal = pair
    goal.reset(seed=0)
    goal._heading = (math.sqrt(0.5), math.sqrt(0.5))
    # (1, 1) along/across at a 45° bearing is (0, √2) in world axes: y is clipped to 1
    assert goal._to_world(1.0, 1.0) == pytest.approx((0.0, 1.0), abs=1e-9)
    assert goal._to_world(1.0, 0.0) == pytest.approx((math.sqrt(0.5), math.sqrt(0.5)))


def test_bad_frame_is_refused_naming_the_value():
    with pytest.raises(ValueError, match=r"frame='body' is invalid; allowed: one of world, goal"):
        SphereNavEnv(frame="body")


def test_frame_is_part_of_the_checkpoint_layout(tmp_path):
    """A goal-frame checkpoint is refused on a world-frame env of the same shape, and accepted on its own."""
    from nrnh_torchrl.evaluation.policy_io import LoadedCheckpoint, check_compatible

    cfg = compose_cfg(["+experiment=stage1_best", "env.params.frame=goal",
                       "env.params.observation=[lidar,lidar_rate,velocity,goal_dist]"])
    env_cfg = {"id": cfg.env.id, "name": "stage1", "params": dict(cfg.env.params)}
    ckpt = LoadedCheckpoint(tmp_path / "ckpt.pt", {"config": {"env": env_cfg, "reward": None}})
    check_compatible(ckpt, env_cfg)
    world = {**env_cfg, "params": {**env_cfg["params"], "frame": "world"}}
    with pytest.raises(CheckpointError, match="frame=goal"):
        check_compatible(ckpt, world)
