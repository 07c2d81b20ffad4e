"""B-spline smoothing keeps the ends and speeds a zig-zag up; timing follows trapezoidal profiles; IK tracks."""

import numpy as np
import pytest

from nrnh_torchrl.ur3.smoothing import (
    corner_caps,
    path_report,
    smooth_path,
    track_ik,
    traverse_time,
    turning_curvature,
)

START = np.array([0.30, -0.05, 0.20])


def zigzag(n=40):
    steps = [np.array([0.005, 0, 0]) if i % 2 == 0 else np.array([0, 0.005, 0]) for i in range(n)]
    return np.vstack([START, START + np.cumsum(steps, axis=0)])


def test_smoothing_keeps_the_endpoints():
    path = zigzag()
    for control in (None, 10):
        smooth = smooth_path(path, degree=3, samples=150, control_points=control).points
        assert len(smooth) == 150
        assert np.array_equal(smooth[0], path[0]) and np.array_equal(smooth[-1], path[-1])
        # inside the control points' convex hull, so inside any box that holds the path
        assert np.all(smooth >= path.min(axis=0) - 1e-12) and np.all(smooth <= path.max(axis=0) + 1e-12)


def test_smoothing_shortens_flattens_and_speeds_up_a_zigzag():
    path = zigzag()
    report, smooth = path_report(path)
    assert report.length_bspline_m < report.length_raw_m == pytest.approx(0.2)
    assert report.peak_curvature_bspline < report.peak_curvature_raw / 3
    assert report.time_bspline_s < report.time_default_s / 2
    assert report.ik_error_max_m < 1e-3
    assert report.max_deviation_m < 0.01


def test_straight_line_times_are_the_trapezoid_formulas():
    line = np.linspace([0.3, 0.0, 0.2], [0.5, 0.0, 0.2], 41)  # 0.2 m in 5 mm pieces, all collinear
    # cruise: L / v + v / a = 2 + 0.2; no stop at collinear points
    assert traverse_time(line, corner_caps(line, 0.1), v_max=0.1, a_max=0.5) == pytest.approx(2.2)
    # a 5 mm hop never reaches v_max: triangle 2 sqrt(L / a)
    hop = line[:2]
    assert traverse_time(hop, corner_caps(hop, 0.1), 0.1, 0.5) == pytest.approx(2 * np.sqrt(0.005 / 0.5))


def test_raw_path_stops_at_every_corner():
    path = zigzag(4)  # four 5 mm legs, three corners: four separate triangles
    assert traverse_time(path, corner_caps(path, 0.1), 0.1, 0.5) == pytest.approx(4 * 2 * np.sqrt(0.005 / 0.5))
    assert turning_curvature(path) == pytest.approx(np.full(3, (np.pi / 2) / 0.005))


def test_track_ik_reaches_every_point_within_a_millimetre():
    path = zigzag(10)
    joints, worst = track_ik(path)
    assert joints.shape == (11, 6) and worst < 1e-3


def test_bad_smoothing_settings_are_refused():
    with pytest.raises(ValueError, match="degree=1"):
        smooth_path(zigzag(), degree=1)
    with pytest.raises(ValueError, match="control_points=1"):
        smooth_path(zigzag(), control_points=1)
