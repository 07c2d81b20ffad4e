"""Obstacle motion formulas (pure NumPy): sinusoid, orbit, frequency smoothing and retargeting, clipping."""

import numpy as np
import pytest

from envs.sim.obstacle_motion import (
    MotionDistribution,
    MotionParameters,
    ObstacleMotion,
    orbital_parameters,
    sinusoidal_parameters,
)

DT = 6 / 240


def fixed_sinusoid(omega=0.5):
    return MotionParameters(
        centers=np.array([[5.0, 5.0]]),
        amplitudes=np.array([[1.0, 0.5]]),
        phases=np.array([[0.3, 1.2]]),
        omegas=np.array([omega]),
        wandering=np.array([False]),
    )


def test_sinusoid_follows_c_plus_amp_sin():
    motion = ObstacleMotion([fixed_sinusoid()], 0.8, 9.2, (0.5, 0.5))
    for _ in range(40):
        motion.advance(DT)
    t = 40 * DT
    expected = np.array([5.0, 5.0]) + np.array([1.0, 0.5]) * np.sin(0.5 * t + np.array([0.3, 1.2]))
    np.testing.assert_allclose(motion.positions()[0], expected, atol=1e-12)


def test_positions_are_clipped_to_the_bounds():
    part = fixed_sinusoid()._replace(centers=np.array([[1.0, 9.0]]), amplitudes=np.array([[1.8, 1.8]]))
    motion = ObstacleMotion([part], 0.8, 9.2, (0.5, 0.5))
    seen = []
    for _ in range(600):
        motion.advance(DT)
        seen.append(motion.positions()[0])
    seen = np.array(seen)
    assert seen.min() >= 0.8 and seen.max() <= 9.2
    assert np.isclose(seen[:, 0].min(), 0.8) and np.isclose(seen[:, 1].max(), 9.2)


def test_orbit_is_an_ellipse_with_constant_omega():
    rng = np.random.default_rng(0)
    part = orbital_parameters(rng, np.array([[5.0, 5.0]]), (0.4, 0.6))
    omega = part.omegas[0]
    theta0 = part.phases[0, 1]
    ax, ay = part.amplitudes[0]
    assert 0.8 <= ax <= 1.8 and 0.8 <= ay <= 1.8 and 0.4 <= omega <= 0.6
    motion = ObstacleMotion([part], 0.0, 10.0, (0.4, 0.6))
    for _ in range(200):
        motion.advance(DT)
    theta = theta0 + omega * 200 * DT
    np.testing.assert_allclose(
        motion.positions()[0], [5 + ax * np.cos(theta), 5 + ay * np.sin(theta)], atol=1e-9
    )
    assert motion.omegas[0] == omega


def test_smoothing_moves_omega_four_percent_towards_its_target():
    rng = np.random.default_rng(1)
    part = fixed_sinusoid(omega=0.4)._replace(wandering=np.array([True]))
    motion = ObstacleMotion([part], 0.0, 10.0, (0.2, 0.9), rng)
    motion.omega_targets[:] = 0.9
    motion.retarget_at[:] = np.inf
    motion._next_retarget = np.inf
    theta_before = motion.theta.copy()
    motion.advance(DT)
    assert motion.omegas[0] == pytest.approx(0.96 * 0.4 + 0.04 * 0.9)
    assert motion.theta[0] == pytest.approx(theta_before[0] + 0.4 * DT)


def test_targets_are_redrawn_on_schedule_within_bounds():
    rng = np.random.default_rng(2)
    centers = np.full((3, 2), 5.0)
    part = sinusoidal_parameters(rng, centers, (0.25 * 0.45, 0.80 * 0.45))
    motion = ObstacleMotion([part], 0.8, 9.2, (0.25 * 0.45, 0.80 * 0.45), rng)
    first_due = motion.retarget_at.copy()
    assert np.all((1.2 <= first_due) & (first_due <= 3.0))
    redraws = 0
    for _ in range(round(12.0 / DT)):
        before = motion.omega_targets.copy()
        motion.advance(DT)
        redraws += int(np.sum(before != motion.omega_targets))
        assert np.all((0.25 * 0.45 <= motion.omega_targets) & (motion.omega_targets <= 0.80 * 0.45))
        assert np.all((0.25 * 0.45 <= motion.omegas) & (motion.omegas <= 0.80 * 0.45))
    # 12 s at one redraw per 1.2–3.0 s: 4 to 10 redraws per obstacle.
    assert 3 * 4 <= redraws <= 3 * 10
    assert np.all(motion.retarget_at > motion.time)


def test_sinusoid_draws_have_a_useful_amplitude():
    rng = np.random.default_rng(3)
    part = sinusoidal_parameters(rng, np.zeros((2000, 2)), (0.1, 0.2))
    norms = np.linalg.norm(part.amplitudes, axis=1)
    assert norms.min() >= 0.5
    assert part.amplitudes.max() <= 1.8 and part.amplitudes.min() >= 0.0
    assert np.all((0 <= part.phases) & (part.phases <= 2 * np.pi))


def test_mixed_parts_stack_and_wandering_needs_an_rng():
    rng = np.random.default_rng(4)
    dist = MotionDistribution()
    parts = [
        sinusoidal_parameters(rng, np.full((2, 2), 5.0), (0.3, 0.5), dist),
        orbital_parameters(rng, np.full((1, 2), 5.0), (0.3, 0.5), dist),
    ]
    motion = ObstacleMotion(parts, 0.8, 9.2, (0.3, 0.5), rng)
    assert len(motion) == 3 and motion.wandering.tolist() == [True, True, False]
    with pytest.raises(ValueError, match="need an rng"):
        ObstacleMotion(parts, 0.8, 9.2, (0.3, 0.5))
