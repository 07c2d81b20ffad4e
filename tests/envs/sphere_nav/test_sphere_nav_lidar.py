"""Lidar ranges against analytic geometry: walls, a box and a cylinder around a known point."""

import math

import numpy as np
import pytest

from envs import SphereNavEnv
from envs.sim.arena import ObstaclePool, create_sphere, create_walls
from envs.sim.client import PhysicsClient
from envs.sim.lidar import PlanarLidar

A = 10.0
ROBOT = (2.0, 2.0, 0.25)


@pytest.fixture
def scene():
    """Walls around [0, 10]², a robot sphere at (2, 2), a box east of it and a cylinder north of it."""
    sim = PhysicsClient()
    create_walls(sim.id, A)
    create_sphere(sim.id, 0.25, 1.0, 0.05, 0.05, 0.8, position=ROBOT)
    pool = ObstaclePool(sim.id, 0.01)
    pool.box((5.0, 2.0), (0.5, 0.5))  # west face at x = 4.5
    pool.cylinder((2.0, 5.0), 0.4)  # south point at y = 4.6
    yield sim
    sim.close()


def ray_circle(origin, angle, center, radius):
    d = np.array([math.cos(angle), math.sin(angle)])
    oc = np.asarray(center) - np.asarray(origin)
    along = oc @ d
    perp2 = oc @ oc - along**2
    return along - math.sqrt(radius**2 - perp2)


def test_ranges_match_geometry_from_the_centre(scene):
    lidar = PlanarLidar(scene.id, 24, 10.0, start_offset=0.25)
    ranges = lidar.scan(ROBOT)
    assert ranges.shape == (24,)
    assert ranges[0] == pytest.approx(4.5 - 2.0, abs=1e-3)  # +x: the box face
    assert ranges[6] == pytest.approx(4.6 - 2.0, abs=1e-3)  # +y: the cylinder
    assert ranges[12] == pytest.approx(2.0, abs=1e-3)  # -x: the west wall's inner face at x = 0
    assert ranges[18] == pytest.approx(2.0, abs=1e-3)  # -y: the south wall
    assert ranges[15] == pytest.approx(2.0 * math.sqrt(2.0), abs=1e-3)  # 225°: the corner (0, 0)
    # With 5° spacing, 85° meets the cylinder off its axis: analytic ray-circle intersection.
    fine = PlanarLidar(scene.id, 72, 10.0, start_offset=0.25).scan(ROBOT)
    assert fine[17] == pytest.approx(ray_circle(ROBOT[:2], math.radians(85), (2.0, 5.0), 0.4), abs=1e-3)
    # ... and 10° meets the box's west face at x = 4.5.
    assert fine[2] == pytest.approx(2.5 / math.cos(math.radians(10)), abs=1e-3)


def test_the_robots_own_body_is_never_hit_and_ranges_are_capped(scene):
    lidar = PlanarLidar(scene.id, 8, 1.5, start_offset=0.25)
    ranges = lidar.scan(ROBOT)
    assert np.all(ranges > 0.25)  # nothing at the robot's surface
    assert ranges.max() == pytest.approx(1.5)  # everything is farther than the range
    assert np.all(ranges <= 1.5)


def test_fraction_mode_reports_the_raw_hit_fraction(scene):
    lidar = PlanarLidar(scene.id, 24, 10.0, start_offset=0.25, report_fraction=True)
    fractions = lidar.scan(ROBOT)
    assert lidar.high == 1.0
    assert fractions[12] == pytest.approx((2.0 - 0.25) / (10.0 - 0.25), abs=1e-4)
    assert np.all((0.0 <= fractions) & (fractions <= 1.0))


def test_env_lidar_sees_the_walls_around_a_fixed_start():
    env = SphereNavEnv(n_static=0, n_dynamic=0, start=(3.0, 2.0), lidar_rays=8, arena_size=A)
    obs, info = env.reset(seed=0)
    x, y = 3.0, 2.0
    assert obs[0] == pytest.approx(A - x, abs=1e-3)  # east
    assert obs[1] == pytest.approx(min(A - x, A - y) * math.sqrt(2), abs=1e-3)  # north-east
    assert obs[2] == pytest.approx(A - y, abs=1e-3)  # north
    assert obs[4] == pytest.approx(x, abs=1e-3)  # west
    assert obs[6] == pytest.approx(y, abs=1e-3)  # south
    assert info["min_lidar"] == pytest.approx(y, abs=1e-3)
    env.close()


def test_legacy_fraction_flows_into_observation_and_info():
    kw = dict(n_static=0, n_dynamic=0, start=(3.0, 2.0), lidar_rays=8)
    env = SphereNavEnv(legacy_lidar_fraction=True, **kw)
    obs, info = env.reset(seed=0)
    rng = env.config.lidar_range_m
    assert env.observation_space.high[:8].max() == 1.0
    assert obs[6] == pytest.approx((2.0 - 0.25) / (rng - 0.25), abs=1e-4)
    assert info["min_lidar"] == pytest.approx(obs[:8].min(), abs=1e-6)
    env.close()
