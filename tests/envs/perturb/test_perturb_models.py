"""The perturbation models on their own: sensor noise and faults, actuation delay and lag, dynamics draws,
image perturbations and the option checks."""

from __future__ import annotations

import numpy as np
import pytest

from envs.perturb.actuation import ContinuousActuation, DelayedCommands
from envs.perturb.config import (
    CAR_OPTIONS,
    SPHERENAV_OPTIONS,
    Perturbations,
    parse_perturbations,
    unperturbed,
)
from envs.perturb.dynamics import draw_dynamics
from envs.perturb.images import perturb_views
from envs.perturb.rng import episode_generator
from envs.perturb.sensors import RangeSensorModel


def test_range_noise_has_the_stated_sigma_and_stays_in_range():
    model = RangeSensorModel(max_range=10.0, noise_m=0.1)
    model.start(np.random.default_rng(0), 24)
    true = np.full(20000, 5.0)
    got = model(true, np.random.default_rng(1))
    assert abs(np.std(got - true) - 0.1) < 0.005
    assert abs(np.mean(got - true)) < 0.005
    near = model(np.full(1000, 0.01), np.random.default_rng(2))
    assert near.min() >= 0.0  # clipped at zero, never negative


def test_proportional_noise_grows_with_range():
    model = RangeSensorModel(max_range=20.0, noise_rel=0.05)
    rng = np.random.default_rng(0)
    short = model(np.full(20000, 1.0), rng) - 1.0
    long = model(np.full(20000, 10.0), rng) - 10.0
    assert abs(np.std(short) - 0.05) < 0.005 and abs(np.std(long) - 0.5) < 0.05


def test_dropout_reads_max_range_at_the_stated_rate():
    model = RangeSensorModel(max_range=10.0, dropout=0.2)
    got = model(np.full(20000, 3.0), np.random.default_rng(0))
    missed = got == 10.0
    assert abs(missed.mean() - 0.2) < 0.01
    assert np.all(got[~missed] == 3.0)


def test_quantisation_rounds_to_the_resolution():
    model = RangeSensorModel(max_range=10.0, quantum_m=0.25)
    got = model(np.array([0.1, 0.13, 1.37, 9.99]), np.random.default_rng(0))
    np.testing.assert_allclose(got, [0.0, 0.25, 1.25, 10.0])


def test_stuck_rays_hold_their_first_reading_for_the_episode():
    model = RangeSensorModel(max_range=10.0, stuck=0.5)
    rng = np.random.default_rng(3)
    model.start(rng, 24)
    first = model(np.linspace(1, 2, 24), rng)
    later = model(np.linspace(5, 6, 24), rng)
    stuck = later == first
    assert 4 <= stuck.sum() <= 20  # about half the rays
    np.testing.assert_allclose(later[~stuck], np.linspace(5, 6, 24)[~stuck])
    model.start(rng, 24)  # a new episode frees them and draws again
    np.testing.assert_allclose(model(np.full(24, 7.0), rng), 7.0)


def test_delay_returns_zero_then_the_commands_in_order():
    act = ContinuousActuation(dim=2, dt=0.025, delay_steps=2)
    act.start()
    rng = np.random.default_rng(0)
    out = [act(np.array([k, -k]) / 10, rng).tolist() for k in range(1, 5)]
    assert out == [[0.0, 0.0], [0.0, 0.0], [0.1, -0.1], [0.2, -0.2]]
    act.start()  # a new episode empties the queue
    assert act(np.array([0.5, 0.5]), rng).tolist() == [0.0, 0.0]


def test_lag_is_a_first_order_step_response():
    dt, tau = 0.025, 0.1
    act = ContinuousActuation(dim=1, dt=dt, lag_s=tau)
    act.start()
    rng = np.random.default_rng(0)
    got = [float(act(np.array([1.0]), rng)[0]) for _ in range(5)]
    alpha = dt / (tau + dt)
    np.testing.assert_allclose(got, [1 - (1 - alpha) ** k for k in range(1, 6)])


def test_action_noise_is_clipped_to_the_action_bounds():
    act = ContinuousActuation(dim=2, dt=0.025, noise=0.5)
    act.start()
    got = np.array([act(np.array([0.9, -0.9]), np.random.default_rng(k)) for k in range(500)])
    assert got.max() <= 1.0 and got.min() >= -1.0 and got.std() > 0.1


def test_discrete_commands_are_delayed_with_nothing_at_first():
    delay = DelayedCommands(1)
    delay.start()
    assert [delay(a) for a in (2, 0, 3)] == [None, 2, 0]
    assert DelayedCommands(0)(3) == 3


def test_dynamics_draws_stay_inside_their_ranges_and_off_stays_nominal():
    pz = Perturbations(mass_rel=0.5, restitution=(0.2, 0.4))
    draws = [draw_dynamics(pz, np.random.default_rng(k)) for k in range(200)]
    masses = [d.mass for d in draws]
    assert 0.5 <= min(masses) < 0.6 and 1.4 < max(masses) <= 1.5
    assert all(0.2 <= d.restitution <= 0.4 for d in draws)
    assert {d.friction for d in draws} == {1.0} and {d.obstacle_speed for d in draws} == {1.0}


def test_episode_generator_does_not_advance_its_parent_and_is_reproducible():
    parent = np.random.default_rng(11)
    a = episode_generator(parent).random(3)
    b = episode_generator(parent).random(3)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(parent.random(3), np.random.default_rng(11).random(3))
    assert not np.array_equal(episode_generator(np.random.default_rng(12)).random(3), a)


def test_image_perturbations():
    views = np.full((3, 8, 16), 100, dtype=np.uint8)
    views[:, :, 8:] = 200
    rng = np.random.default_rng(0)
    assert np.array_equal(perturb_views(views, Perturbations(), rng), views)
    bright = perturb_views(views, Perturbations(image_brightness=80.0), rng)
    assert bright.max() == 255 and bright.min() == 180  # clipped at white
    flat = perturb_views(views, Perturbations(image_contrast=0.0), rng)
    assert np.all(flat == 128)
    blurred = perturb_views(views, Perturbations(image_blur_px=5), rng)
    assert np.all(blurred[:, :, 0] == 100) and 100 < blurred[0, 0, 7] < 200  # the edge is smeared
    noisy = perturb_views(views, Perturbations(image_noise=10.0), rng)
    assert 8.0 < np.std(noisy.astype(float) - views) < 12.0


def test_all_off_is_no_perturbation():
    assert unperturbed(None) and unperturbed({}) and unperturbed({"lidar_noise_m": 0, "image_contrast": 1.0})
    assert not unperturbed({"lidar_noise_m": 0.01})
    assert parse_perturbations({"lidar_noise_m": 0.0}, "SphereNav", SPHERENAV_OPTIONS) is None


@pytest.mark.parametrize(("options", "message"), [
    ({"lidar_noise_m": -0.1}, "perturb.lidar_noise_m=-0.1 is invalid"),
    ({"lidar_dropout": 1.5}, "perturb.lidar_dropout=1.5 is invalid"),
    ({"action_delay_steps": 1.5}, "perturb.action_delay_steps=1.5 is invalid"),
    ({"mass_rel": 1.0}, "perturb.mass_rel=1.0 is invalid"),
    ({"actuation_scale": 0.0}, "perturb.actuation_scale=0.0 is invalid"),
    ({"restitution": [0.8, 0.2]}, "perturb.restitution=[0.8, 0.2] is invalid"),
    ({"lidar_noise_m": "loud"}, "perturb.lidar_noise_m='loud' is invalid"),
    ({"lidar_noise": 0.1}, "unknown perturbation(s) ['lidar_noise']"),
    ({"image_noise": 5.0}, "do not apply to the SphereNav env"),
])
def test_bad_options_name_the_value_and_what_is_allowed(options, message):
    with pytest.raises(ValueError, match=None) as err:
        parse_perturbations(options, "SphereNav", SPHERENAV_OPTIONS)
    assert message in str(err.value) and "allowed" in str(err.value)
    assert "\n" not in str(err.value)


def test_the_car_refuses_lidar_options():
    with pytest.raises(ValueError, match="do not apply to the CarSearch env"):
        parse_perturbations({"lidar_dropout": 0.1}, "CarSearch", CAR_OPTIONS)


def test_every_option_is_documented_with_its_units():
    from pathlib import Path

    from envs.perturb.config import NAMES

    page = (Path(__file__).resolve().parents[3] / "docs" / "robustness.md").read_text()
    missing = [name for name in NAMES if f"| `{name}` |" not in page]
    assert not missing, f"docs/robustness.md lacks {missing}"
