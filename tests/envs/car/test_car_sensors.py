"""Ultrasonic ranges against geometry, collision bits / cases on crafted scenes, and the three camera views."""

import math

import numpy as np
import pytest

from envs.car.search import COLLISION_CASES, collision_case
from tests.car_scenes import HEAD_AHEAD, head, scene_env

POSE = (1.0, 1.0, 0.0)  # rear axle at the arena centre, facing +x
HX, HY = head(POSE)


def wall_ahead(gap: float, y: float = 1.0, half_width: float = 0.15) -> dict:
    """A block whose near face is ``gap`` m in front of the sensor head."""
    return {"center": [HX + gap + 0.05, y], "size": [0.10, 2 * half_width]}


@pytest.mark.parametrize("gap", [0.05, 0.12, 0.24, 0.40])
def test_front_reading_is_the_distance_to_the_block_face(tmp_path, gap):
    env = scene_env(tmp_path, [wall_ahead(gap)])
    try:
        _, info = env.reset(seed=0, options={"pose": list(POSE), "target": [0.2, 1.8]})
        assert info["ultrasonic"] == pytest.approx(gap, abs=2e-3)
        assert info["front_blocked"] == (gap < 0.25)
    finally:
        env.close()


def test_beam_sees_an_off_axis_block_only_inside_its_cone(tmp_path):
    # a thin post 0.4 m ahead, 5° or 12° off the axis; the fan covers ±7.5°
    def reading(angle_deg):
        px, py = HX + 0.4 * math.cos(math.radians(angle_deg)), HY + 0.4 * math.sin(math.radians(angle_deg))
        env = scene_env(tmp_path, [{"center": [px, py], "size": [0.02, 0.02]}])
        try:
            return env.reset(seed=0, options={"pose": list(POSE), "target": [0.2, 1.8]})[1]["ultrasonic"]
        finally:
            env.close()

    assert reading(5.0) == pytest.approx(0.39, abs=0.015)
    assert reading(12.0) == pytest.approx(2.0 - HX, abs=0.01)  # misses the post, echoes off the arena wall


def test_readings_are_clipped_to_the_sensor_range(tmp_path):
    env = scene_env(tmp_path, [], arena=9.0)
    try:
        far = env.reset(seed=0, options={"pose": [1.0, 4.5, 0.0], "target": [0.2, 8.8]})[1]
        assert far["ultrasonic"] == pytest.approx(4.0)  # no echo within 4 m
    finally:
        env.close()
    env = scene_env(tmp_path, [wall_ahead(0.005)])
    try:
        near = env.reset(seed=0, options={"pose": list(POSE), "target": [0.2, 1.8]})[1]
        assert near["ultrasonic"] == pytest.approx(0.02)  # closer than 2 cm still reads 2 cm
    finally:
        env.close()


def side_block(side: str) -> dict:
    """A block beside the front-left or front-right of the head, about 0.15 m along the 15° / 165° servo rays."""
    y = HY + 0.21 if side == "left" else HY - 0.21
    return {"center": [HX + 0.10, y], "size": [0.24, 0.10]}


@pytest.mark.parametrize(
    ("left", "front", "right"),
    [(0, 1, 0), (0, 1, 1), (1, 1, 0), (1, 1, 1), (0, 0, 0), (1, 0, 1)],
)
def test_collision_bits_and_table_1_case_on_crafted_scenes(tmp_path, left, front, right):
    blocks = ([wall_ahead(0.15)] if front else []) + ([side_block("left")] if left else []) + (
        [side_block("right")] if right else [])
    env = scene_env(tmp_path, blocks)
    try:
        _, info = env.reset(seed=0, options={"pose": list(POSE), "target": [0.2, 1.8]})
        assert info["collision_bits"].tolist() == [left, front, right]
        expected = {(0, 1, 0): 1, (0, 1, 1): 2, (1, 1, 0): 3, (1, 1, 1): 4}.get((left, front, right), 0)
        assert info["collision_case"] == expected
        # left / right readings: short when blocked, the far arena otherwise
        ranges = info["ranges"]
        assert (ranges[0] < 0.25) == bool(left) and (ranges[2] < 0.25) == bool(right)
        # views are taken exactly when the front is blocked (the paper's trigger)
        assert info["views_taken"] == bool(front)
    finally:
        env.close()


def test_table_1_mapping():
    assert COLLISION_CASES == {(0, 1, 0): 1, (0, 1, 1): 2, (1, 1, 0): 3, (1, 1, 1): 4}
    for bits in [(0, 0, 0), (1, 0, 0), (0, 0, 1), (1, 0, 1)]:
        assert collision_case(bits) == 0


@pytest.mark.parametrize(("view", "bearing_deg"), [(0, 75.0), (1, 0.0), (2, -75.0)])
def test_each_view_faces_its_servo_angle(tmp_path, view, bearing_deg):
    """The cube straight along a servo direction shows in that view only ([left, front, right] = 165°, 90°, 15°)."""
    b = math.radians(bearing_deg)
    target = [HX + 0.5 * math.cos(b), HY + 0.5 * math.sin(b)]
    env = scene_env(tmp_path, [], camera_trigger="always")
    try:
        obs, info = env.reset(seed=0, options={"pose": list(POSE), "target": target})
        pixels = info["target_pixels"]
        assert pixels[view] > 200
        assert all(pixels[k] == 0 for k in range(3) if k != view)
        assert info["target_in_view"].tolist() == [int(k == view) for k in range(3)]
        views = obs["views"]
        assert views.shape == (3, 150, 150) and views.dtype == np.uint8
        assert all(not np.array_equal(views[i], views[j]) for i, j in [(0, 1), (1, 2), (0, 2)])
        # the servo yaws: heading + (angle - 90°)
        assert env.view_yaws == pytest.approx((math.radians(75), 0.0, math.radians(-75)))
    finally:
        env.close()


def test_views_follow_the_car_heading(tmp_path):
    """Turning the car by 90° left moves what the front view saw into the right view."""
    env = scene_env(tmp_path, [], camera_trigger="always")
    try:
        target = [HX + 0.6, HY]
        first = env.reset(seed=0, options={"pose": list(POSE), "target": target})[1]["target_pixels"]
        # the head facing +y from a spot where the cube lies 75° to the right of the heading
        hx, hy = target[0] - 0.6 * math.cos(math.radians(15)), target[1] - 0.6 * math.sin(math.radians(15))
        pose = [hx, hy - HEAD_AHEAD, math.pi / 2]
        second = env.reset(seed=0, options={"pose": pose, "target": target})[1]["target_pixels"]
        assert first[1] > 0 and first[0] == first[2] == 0
        assert second[2] > 0 and second[1] == 0
    finally:
        env.close()
