"""Start and layout rejection sampling: bounds, clearances, and clear errors when there is no room."""

import math

import numpy as np
import pytest

from envs.sim.sampling import LayoutSpec, Region, SamplingError, sample_layout, sample_start

GOAL = (8.0, 8.0)


def spec(**kw):
    base = dict(
        arena_size=10.0,
        n_static=3,
        n_dynamic=3,
        n_orbital=1,
        box_half_extent_range=(0.45, 1.10),
        cylinder_radius_range=(0.35, 0.55),
        static_clearance=2.0,
        dynamic_clearance=2.2,
        robot_radius=0.25,
        omega_bounds=(0.1, 0.4),
    )
    return LayoutSpec(**{**base, **kw})


@pytest.mark.parametrize("seed", range(5))
def test_layout_respects_bounds_and_clearances(seed):
    rng = np.random.default_rng(seed)
    s = spec()
    start = sample_start(rng, 0.6, 1.5, GOAL, 3.0, None, s)
    assert np.all((0.6 <= start) & (start <= 1.5))
    layout = sample_layout(rng, rng, s, (Region.point(GOAL), Region.point(start)), start)
    assert len(layout.boxes) == 3 and len(layout.cylinders) == 3
    for box in layout.boxes:
        fp = box.footprint
        assert 0.0 <= fp.lo[0] and fp.hi[0] <= 10.0 and 0.0 <= fp.lo[1] and fp.hi[1] <= 10.0
        assert all(0.45 <= h <= 1.10 for h in box.half_extents)
        assert math.dist(box.center, start) >= 2.0 and math.dist(box.center, GOAL) >= 2.0
    for i, a in enumerate(layout.boxes):
        for b in layout.boxes[i + 1 :]:
            assert a.footprint.distance_to_region(b.footprint) > 0.0
    for cyl in layout.cylinders:
        assert math.dist(cyl.center, start) >= 2.2 and math.dist(cyl.center, GOAL) >= 2.2
        assert 0.35 <= cyl.radius <= 0.55
    assert layout.start_is_clear(start, s)
    assert layout.motion.wandering.tolist() == [True, True, False]


def test_fixed_layout_keeps_the_whole_start_square_clear():
    s = spec()
    square = Region((0.6, 0.6), (1.5, 1.5))
    layout = sample_layout(
        np.random.default_rng(7), np.random.default_rng(0), s, (Region.point(GOAL), square)
    )
    for box in layout.boxes:
        assert square.distance_to_point(box.center) >= 2.0
    for cyl in layout.cylinders:
        assert square.distance_to_point(cyl.center) >= 2.2


def test_start_is_redrawn_away_from_the_goal():
    rng = np.random.default_rng(0)
    for _ in range(50):
        start = sample_start(rng, 0.0, 5.0, (4.0, 4.0), 3.0, None, spec())
        assert math.dist(start, (4.0, 4.0)) >= 3.0


def test_impossible_scenes_fail_clearly():
    with pytest.raises(SamplingError, match="could not place static box 1 of 3 .* static_clearance=20.0"):
        sample_layout(
            np.random.default_rng(0),
            None,
            spec(static_clearance=20.0, max_tries=50),
            (Region.point(GOAL), Region.point((1, 1))),
        )
    with pytest.raises(SamplingError, match="start_goal_min_dist"):
        sample_start(np.random.default_rng(0), 0.6, 1.5, (1.0, 1.0), 3.0, None, spec(max_tries=50))
    assert issubclass(SamplingError, ValueError)
