"""Car kinematics (paper eqs. 13-15) and the macro actions built on it."""

import math

import numpy as np
import pytest

from envs.car.actions import ACTION_NAMES, MacroTiming, continuous_to_index, macro_segments, turn_angle
from envs.sim.car_kinematics import CarGeometry, Segment, advance, substeps


def drive(pose, speed, curvature, duration, n):
    x, y, th = pose
    for _ in range(n):
        x, y, th = advance(x, y, th, speed, curvature, duration / n)
    return x, y, th


def test_straight_line_covers_speed_times_time_along_the_heading():
    heading = 0.7
    x, y, th = drive((1.0, 2.0, heading), 0.25, 0.0, 2.0, 37)
    assert th == heading
    assert math.hypot(x - 1.0, y - 2.0) == pytest.approx(0.5, abs=1e-12)
    assert math.atan2(y - 2.0, x - 1.0) == pytest.approx(heading, abs=1e-12)
    # reversing retraces the same line
    xb, yb, _ = drive((x, y, th), -0.25, 0.0, 2.0, 5)
    assert (xb, yb) == pytest.approx((1.0, 2.0), abs=1e-12)


@pytest.mark.parametrize("steer", [1.0, -1.0, 0.5])
def test_constant_steering_traces_a_circle_of_radius_wheelbase_over_tan_delta(steer):
    geo = CarGeometry()
    kappa = geo.curvature(steer)
    radius = geo.wheelbase / math.tan(math.radians(abs(steer) * geo.max_steer_deg))
    assert 1.0 / abs(kappa) == pytest.approx(radius)
    # centre of the circle: one radius to the left (steer > 0) or right of the start heading (+x)
    centre = (0.0, math.copysign(radius, kappa))
    x, y, th = 0.0, 0.0, 0.0
    for _ in range(200):
        x, y, th = advance(x, y, th, 0.25, kappa, 0.05)
        assert math.dist((x, y), centre) == pytest.approx(radius, abs=1e-9)
    # θ̇ = u2 = u1·κ
    assert th == pytest.approx(0.25 * kappa * 200 * 0.05)
    # the same arc in one substep or in many ends in the same place (exact arc integration)
    assert drive((0, 0, 0), 0.25, kappa, 1.3, 1) == pytest.approx(drive((0, 0, 0), 0.25, kappa, 1.3, 50), abs=1e-12)


def test_default_minimum_turn_radius_suits_a_small_car():
    assert CarGeometry().min_turn_radius == pytest.approx(0.16 / math.tan(math.radians(30.0)))


def test_three_point_turns_rotate_about_a_quarter_turn_each_way():
    timing, geo = MacroTiming(), CarGeometry()
    assert turn_angle(timing, geo) == pytest.approx(math.pi / 2, abs=0.02)
    left = macro_segments("left", timing)
    right = macro_segments("right", timing)
    assert len(left) == 2 * timing.turn_repeats
    # reverse with the wheels turned away, then forward turned towards: both halves rotate the same way
    assert [s.speed > 0 for s in left] == [False, True] * timing.turn_repeats
    assert all(a.steer == -b.steer for a, b in zip(left, right))
    x, y, th = 0.0, 0.0, 0.0
    for seg in left:
        x, y, th = drive((x, y, th), seg.speed, geo.curvature(seg.steer), seg.duration, 7)
    assert th == pytest.approx(turn_angle(timing, geo))
    assert math.hypot(x, y) < 0.3  # a pivot near the spot, not a drive across the arena


def test_forward_and_back_are_straight_timed_drives():
    timing = MacroTiming()
    assert macro_segments("forward", timing) == (Segment(0.25, 0.0, 1.0),)
    assert macro_segments("back", timing) == (Segment(-0.25, 0.0, 0.5),)


def test_unknown_action_name_is_rejected_with_the_allowed_names():
    with pytest.raises(ValueError, match="'jump'.*forward, left, right, back"):
        macro_segments("jump", MacroTiming())


def test_substeps_cover_the_segment_with_at_most_max_dt():
    n, dt = substeps(Segment(0.25, 0.0, 1.0), 0.03)
    assert n == 34 and n * dt == pytest.approx(1.0) and dt <= 0.03


def test_continuous_value_maps_to_equal_bins_in_action_order():
    values = np.linspace(-1.0, 1.0, 401)
    bins = [continuous_to_index(v, 4) for v in values]
    assert bins[0] == 0 and bins[-1] == 3
    assert [continuous_to_index(v, 4) for v in (-0.75, -0.25, 0.25, 0.75)] == [0, 1, 2, 3]
    assert np.bincount(bins).tolist() == [100, 100, 100, 101]
    assert ACTION_NAMES == ("forward", "left", "right", "back")
    with pytest.raises(ValueError, match="not finite"):
        continuous_to_index(float("nan"), 4)
