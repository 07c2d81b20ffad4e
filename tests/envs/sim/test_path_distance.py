"""The shortest-path goal distance round the static boxes (envs/sim/path_distance.py, goal_metric: path)."""

import math

import numpy as np
import pytest

from envs.sim.path_distance import CORNER_GAP, PathDistance
from envs.sphere_nav.env import SphereNavEnv

R = 0.25


def one_box(goal=(8.0, 8.0), center=(4.5, 4.5), half=(1.0, 1.0), arena=10.0):
    return PathDistance(goal, np.array([center]), np.array([half]), R, arena)


def test_without_boxes_or_with_the_goal_in_sight_it_is_the_straight_line():
    free = PathDistance((8.0, 8.0), np.zeros((0, 2)), np.zeros((0, 2)), R, 10.0)
    d, ux, uy = free.query(2.0, 5.0)
    assert d == pytest.approx(math.hypot(6.0, 3.0)) and (ux, uy) == pytest.approx((6 / d, 3 / d))
    d, ux, uy = one_box().query(1.0, 8.0)  # the box is below the line y = 8
    assert d == pytest.approx(7.0) and (ux, uy) == pytest.approx((1.0, 0.0))


def test_a_box_across_the_line_is_walked_round_by_its_grown_corner():
    # from (1, 1) the diagonal to (8, 8) runs through the box; both ways round pass a corner of the box grown
    # by the radius, (3.25, 5.75) or (5.75, 3.25), and are equally long
    corner = np.array([3.25 - CORNER_GAP, 5.75 + CORNER_GAP])
    expected = np.linalg.norm(corner - [1, 1]) + np.linalg.norm([8, 8] - corner)
    d, ux, uy = one_box().query(1.0, 1.0)
    assert d == pytest.approx(expected) and d > math.hypot(7.0, 7.0) + 0.5
    first_leg = {tuple(np.round((c - [1, 1]) / np.linalg.norm(c - [1, 1]), 6)) for c in (corner, corner[::-1])}
    assert tuple(np.round((ux, uy), 6)) in first_leg


def test_moving_along_the_first_leg_is_progress_and_so_is_stepping_aside_in_front_of_a_box():
    field = one_box()
    d0, ux, uy = field.query(1.0, 1.0)
    d1, _, _ = field.query(1.0 + 0.1 * ux, 1.0 + 0.1 * uy)
    assert d0 - d1 == pytest.approx(0.1, abs=1e-9)
    # facing the box's middle with the goal straight behind it: a sideways step gains nothing along the line
    # but most of the step along the path (whose first leg runs to the grown corner)
    ahead = one_box(goal=(4.5, 8.0))
    before, after = ahead.query(4.5, 2.5)[0], ahead.query(4.6, 2.5)[0]
    assert math.hypot(0.1, 5.5) - 5.5 < 1e-3 and before - after > 0.08


def test_a_gap_narrower_than_the_robot_is_closed():
    # the box leaves 0.3 m to the west wall, less than the 0.5 m diameter: the path must go east of it
    field = one_box(goal=(1.0, 9.0), center=(2.8, 5.0), half=(2.5, 0.5))
    d, ux, _ = field.query(1.0, 1.0)
    assert ux > 0 and d > 2 * (5.3 + R - 1.0)
    wide = one_box(goal=(1.0, 9.0), center=(3.8, 5.0), half=(2.5, 0.5))  # a 1.3 m gap: straight up through it
    assert wide.query(1.0, 1.0)[0] == pytest.approx(8.0)


def test_a_point_touching_a_grown_box_steps_out_of_it_first():
    field = one_box()
    d, ux, uy = field.query(3.3, 4.5)  # in the grown box, 0.05 m from the box's west face
    out = field.query(3.25 - CORNER_GAP, 4.5)[0]
    assert d == pytest.approx(out + 0.05 + CORNER_GAP) and d > math.hypot(4.7, 3.5) + 0.3
    assert math.hypot(ux, uy) == pytest.approx(1.0)


@pytest.mark.parametrize("metric", ["path", "safe_path"])
def test_env_path_metric_changes_the_reward_only(metric):
    path, line = SphereNavEnv(stage=1, goal_metric=metric), SphereNavEnv(stage=1)
    try:
        longer = differ = 0
        for seed in range(30):
            (o1, i1), (o2, i2) = path.reset(seed=seed), line.reset(seed=seed)
            assert np.array_equal(o1, o2) and i1["goal_distance"] == i2["goal_distance"]
            rng = np.random.default_rng(seed)
            for _ in range(40):
                a = rng.uniform(-1, 1, 2).astype(np.float32)
                (o1, r1, t1, u1, i1), (o2, r2, t2, u2, i2) = path.step(a), line.step(a)
                assert np.array_equal(o1, o2) and (t1, u1) == (t2, u2) and i1["goal_distance"] == i2["goal_distance"]
                differ += r1 != r2
                if t1 or u1:
                    break
            longer += path._state.distance > i1["goal_distance"] + 1e-6
        assert longer > 0 and differ > 0  # some scenes have a box across the line
    finally:
        path.close()
        line.close()

def test_an_unknown_goal_metric_or_a_negative_path_cost_is_refused():
    allowed = "allowed: one of euclidean, path, safe_path"
    with pytest.raises(ValueError, match=f"goal_metric='geodesic' is invalid; {allowed}"):
        SphereNavEnv(stage=1, goal_metric="geodesic")
    with pytest.raises(ValueError, match="path_cost=-1.0 is invalid"):
        SphereNavEnv(stage=1, goal_metric="safe_path", path_cost=-1.0)
