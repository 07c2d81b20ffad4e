"""Property-based checks of the env validation: valid settings always simulate, invalid ones are named.

Valid SphereNav settings are drawn inside the ranges that ``envs/sphere_nav/presets.py`` documents and checks
(roomy enough that obstacle placement cannot run out of tries); a few random-action steps must give finite
observations inside the observation space. Invalid settings (out of range, wrong type, non-finite) must be refused
at construction with a ValueError whose message starts with the bad parameter's name. The same for CarSearch with
a handful of examples (it builds a car and a camera), images off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from envs.car.search import CarSearchEnv
from envs.sim.sampling import SamplingError
from envs.sphere_nav.env import SphereNavEnv
from envs.sphere_nav.presets import OBSERVATION_FEATURES

STEPS = 8
FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def sphere_configs(draw: st.DrawFn) -> dict:
    arena = draw(_floats(10.0, 30.0))
    cfg = {
        "arena_size": arena,
        "n_static": draw(st.integers(0, 3)),
        "n_dynamic": draw(st.integers(0, 3)),
        "dynamic_speed_scale": draw(_floats(0.0, 2.0)),
        "orbital_fraction": draw(_floats(0.0, 1.0)),
        "lidar_rays": draw(st.integers(1, 48)),
        "max_steps": draw(st.integers(1, 50)),
        "substeps": draw(st.integers(1, 8)),
        "force_scale": draw(_floats(0.0, 10.0)),
        "robot_radius": draw(_floats(0.1, 0.4)),
        "robot_mass": draw(_floats(0.2, 5.0)),
        "linear_damping": draw(_floats(0.0, 1.0)),
        "angular_damping": draw(_floats(0.0, 1.0)),
        "lateral_friction": draw(_floats(0.0, 1.5)),
        "success_radius": draw(_floats(0.1, 1.0)),
        "observation": draw(st.lists(st.sampled_from(OBSERVATION_FEATURES), min_size=1, unique=True)),
        "force_shield": draw(st.booleans()),
        "legacy_lidar_fraction": draw(st.booleans()),
    }
    lo = draw(st.floats(0.0, 1.0))
    cfg["omega_range"] = [lo, lo + draw(_floats(0.0, 1.0))]
    if draw(st.booleans()):
        cfg["lidar_range"] = cfg["robot_radius"] + draw(_floats(0.5, 20.0))
    return cfg


@FAST
@given(cfg=sphere_configs(), seed=st.integers(0, 2**31 - 1))
def test_valid_spherenav_settings_simulate(cfg, seed):
    env = SphereNavEnv(**cfg)
    try:
        rng = np.random.default_rng(seed)
        obs, _ = env.reset(seed=seed)
        assert obs.dtype == np.float32 and env.observation_space.contains(obs)
        for _ in range(STEPS):
            obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs), obs
            assert math.isfinite(reward) and isinstance(terminated, bool) and isinstance(truncated, bool)
            if terminated or truncated:
                obs, _ = env.reset()
                assert env.observation_space.contains(obs)
    finally:
        env.close()


@st.composite
def crowded_configs(draw: st.DrawFn) -> dict:
    """Small arenas, many obstacles, fixed starts and goals: placement may fail, but only with a clear error."""
    cfg = draw(sphere_configs())
    a = cfg["arena_size"] = draw(_floats(3.0, 12.0))
    cfg["n_static"], cfg["n_dynamic"] = draw(st.integers(0, 6)), draw(st.integers(0, 6))
    cfg["static_clearance"], cfg["dynamic_clearance"] = draw(_floats(0.0, 3.0)), draw(_floats(0.0, 3.0))
    cfg["start_goal_min_dist"] = draw(_floats(0.0, 5.0))
    cfg["start_high"] = draw(_floats(0.7, a))
    for key in ("goal", "start"):
        if draw(st.booleans()):
            cfg[key] = [draw(_floats(0.0, a)), draw(_floats(0.0, a))]
    if draw(st.booleans()):
        cfg["layout_seed"] = draw(st.integers(0, 1000))
    return cfg


@FAST
@given(cfg=crowded_configs(), seed=st.integers(0, 2**31 - 1))
def test_crowded_spherenav_settings_simulate_or_say_what_to_change(cfg, seed):
    env = SphereNavEnv(**cfg)
    try:
        try:
            obs, _ = env.reset(seed=seed)
        except SamplingError as exc:  # a ValueError that names the settings to change
            assert any(k in str(exc) for k in ("clearance", "arena_size", "start_goal_min_dist", "start")), exc
            return
        rng = np.random.default_rng(seed)
        for _ in range(STEPS):
            obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2))
            assert env.observation_space.contains(obs) and math.isfinite(reward), obs
            if terminated or truncated:
                break
    finally:
        env.close()


# parameter -> values that are out of range or of the wrong type
SPHERE_BAD = {
    "arena_size": [0, -3.0, math.nan, math.inf, "big", True, None],
    "n_static": [-1, 1.5, "two", None],
    "n_dynamic": [-2, 0.5, True],
    "lidar_rays": [0, -24, 2.0, "24"],
    "max_steps": [0, -1, 10.5],
    "substeps": [0, math.nan],
    "robot_radius": [0.0, -0.25, math.inf],
    "robot_mass": [0, -1.0],
    "success_radius": [0, -0.1],
    "linear_damping": [-0.1, 1.5, math.nan],
    "orbital_fraction": [1.01, -0.5],
    "force_scale": [-1.0, math.nan, "strong"],
    "dynamic_speed_scale": [-0.1, math.inf],
    "omega_range": [[0.8, 0.2], [-1.0, 1.0], [0.1], "fast", [0.1, math.nan]],
    "box_half_extent_range": [[0.0, 1.0], [1.0, 0.5]],
    "cylinder_radius_range": [[-0.1, 0.5]],
    "lidar_range": [0.1, -5.0, "far"],
    "observation": [[], ["sonar"], ["lidar", "lidar"], "lidar"],
    "force_shield": ["yes", 1],
    "legacy_ground_contact_collision": [0, "false"],
}


@FAST
@given(name_value=st.sampled_from(sorted(SPHERE_BAD)).flatmap(
    lambda name: st.tuples(st.just(name), st.sampled_from(SPHERE_BAD[name]))))
def test_invalid_spherenav_settings_name_the_parameter(name_value):
    name, value = name_value
    with pytest.raises(ValueError) as info:
        SphereNavEnv(**{name: value}).close()
    message = str(info.value)
    named = message.startswith(f"{name}=") or (name == "observation" and "observation feature" in message)
    assert named and "\n" not in message, message


@st.composite
def car_configs(draw: st.DrawFn) -> dict:
    return {
        "action_mode": draw(st.sampled_from(["discrete", "continuous"])),
        "max_steps": draw(st.integers(1, 10)),
        "speed": draw(_floats(0.05, 0.6)),
        "forward_s": draw(_floats(0.1, 2.0)),
        "back_s": draw(_floats(0.1, 1.0)),
        "turn_repeats": draw(st.integers(0, 4)),
        "obstacle_threshold": draw(_floats(0.05, 1.0)),
        "ultrasonic_rays": draw(st.integers(1, 7)),
        "observation": draw(st.lists(st.sampled_from(["ultrasonic", "blocked", "collision_case", "collision_bits",
                                                      "target_in_view", "pose"]), min_size=1, unique=True)),
        "camera_trigger": "never",
        "views_in_obs": False,
        "layout": draw(st.sampled_from(["car_static_a", "car_static_b", "car_static_c", "car_dynamic"])),
    }


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cfg=car_configs(), seed=st.integers(0, 2**31 - 1))
def test_valid_car_settings_simulate(cfg, seed):
    env = CarSearchEnv(**cfg)
    try:
        rng = np.random.default_rng(seed)
        obs, _ = env.reset(seed=seed)
        assert env.observation_space.contains(obs)
        for _ in range(4):
            action = env.action_space.sample() if cfg["action_mode"] == "discrete" else rng.uniform(
                -1, 1, 1).astype(np.float32)
            obs, reward, terminated, truncated, _ = env.step(action)
            assert np.all(np.isfinite(obs)) and env.observation_space.contains(obs) and math.isfinite(reward)
            if terminated or truncated:
                obs, _ = env.reset()
    finally:
        env.close()


CAR_BAD = {
    "max_steps": [0, 2.5, "ten"],
    "speed": [0.0, -0.25, math.nan],
    "turn_repeats": [-1, 1.5],
    "ultrasonic_rays": [0],
    "servo_angles_deg": [[90.0, 15.0, 165.0], [0.0, 90.0, 180.0], [15.0, 90.0]],
    "image_size": [[4, 150], [150], "big"],
    "camera_trigger": ["sometimes"],
    "action_mode": ["analog"],
    "camera_fov_deg": [0.5, 170.0],
    "halt_on_obstacle": ["yes"],
}


@settings(max_examples=15, deadline=None)
@given(name_value=st.sampled_from(sorted(CAR_BAD)).flatmap(
    lambda name: st.tuples(st.just(name), st.sampled_from(CAR_BAD[name]))))
def test_invalid_car_settings_name_the_parameter(name_value):
    name, value = name_value
    with pytest.raises(ValueError) as info:
        CarSearchEnv(**{name: value}).close()
    assert str(info.value).startswith(name), str(info.value)
