"""The failure classifier on crafted trajectories, one per rule of nrnh_torchrl/evaluation/failures.py."""

import math

import numpy as np
import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.failures import (
    FAILURE_KINDS,
    FailureRules,
    classify_failure,
    count_failures,
    loop_turns,
    path_length,
)

RADIUS = 0.55


def line(start, end, steps):
    return np.linspace(start, end, steps + 1)


def circle(centre, r, turns, steps):
    a = np.linspace(0.0, 2 * math.pi * turns, steps + 1)
    return np.stack([centre[0] + r * np.cos(a), centre[1] + r * np.sin(a)], axis=1)


def far(n):
    return np.full(n, 10.0)


def test_success_is_not_a_failure():
    assert classify_failure("success", 0, line((0, 0), (5, 5), 50), np.linspace(7, 0.5, 51), RADIUS) is None


@pytest.mark.parametrize("hit, kind", [(1, "wall_collision"), (2, "static_collision"), (3, "moving_collision"),
                                       (4, "ground_contact"), (0, "other"), (9, "other")])
def test_collisions_by_what_was_hit(hit, kind):
    pos = line((1, 1), (3, 1), 40)
    assert classify_failure("collision", hit, pos, far(41), RADIUS) == kind


def test_collision_inside_goal_radius_wins_over_the_hit_kind():
    pos = line((1, 1), (5, 5), 40)
    dist = np.linspace(6.0, 0.4, 41)  # ends inside the 0.55 m radius
    assert classify_failure("collision", 3, pos, dist, RADIUS) == "goal_radius_collision"
    # just outside the radius: an ordinary moving-obstacle collision
    assert classify_failure("collision", 3, pos, np.linspace(6.0, 0.6, 41), RADIUS) == "moving_collision"


def test_timeout_standing_still_or_dithering_is_freezing():
    rng = np.random.default_rng(0)
    still = np.array([2.0, 2.0]) + rng.normal(0, 0.001, size=(1801, 2))
    # dithering: 2 cm steps back and forth, metres of path but never more than a few cm from one spot
    dither = np.array([2.0, 2.0]) + rng.normal(0, 0.02, size=(1801, 2))
    assert path_length(dither[-900:]) > 10.0 and abs(loop_turns(dither[-900:])) > 0.1
    for pos in (still, dither):
        assert classify_failure("timeout", 0, pos, far(1801), RADIUS) == "freezing_timeout"
    # a loop within the freezing radius is still "not going anywhere"
    assert classify_failure("timeout", 0, circle((5, 5), 0.3, 10, 1800), far(1801), RADIUS) == "freezing_timeout"


def test_moving_first_then_freezing_is_judged_on_the_tail():
    pos = np.concatenate([line((1, 1), (20, 20), 900), np.tile([[20.0, 20.0]], (900, 1))])
    assert classify_failure("timeout", 0, pos, far(len(pos)), RADIUS) == "freezing_timeout"
    # with the whole episode as the tail it is not freezing
    whole = FailureRules(tail_fraction=1.0)
    assert classify_failure("timeout", 0, pos, far(len(pos)), RADIUS, whole) == "other"


def test_timeout_looping_is_circling():
    pos = circle((10, 10), 1.5, turns=6, steps=1800)
    assert loop_turns(pos[-900:]) == pytest.approx(3.0, abs=0.01)
    assert classify_failure("timeout", 0, pos, far(1801), RADIUS) == "circling_timeout"
    # clockwise circling counts too
    assert classify_failure("timeout", 0, pos[::-1].copy(), far(1801), RADIUS) == "circling_timeout"
    # one turn in the tail is under the 2-turn threshold
    assert classify_failure("timeout", 0, circle((10, 10), 1.5, 2, 1800), far(1801), RADIUS) == "other"


def test_timeout_wandering_or_oscillating_is_other():
    straight = line((1, 1), (30, 30), 1800)
    assert classify_failure("timeout", 0, straight, far(1801), RADIUS) == "other"
    back_and_forth = np.stack([2 + 2 * np.sin(np.linspace(0, 40 * math.pi, 1801)), np.full(1801, 3.0)], axis=1)
    assert abs(loop_turns(back_and_forth[-900:])) < 0.5
    assert classify_failure("timeout", 0, back_and_forth, far(1801), RADIUS) == "other"


def test_counts_cover_every_kind_and_skip_successes():
    counts = count_failures([None, "wall_collision", "wall_collision", "freezing_timeout", None])
    assert set(counts) == set(FAILURE_KINDS)
    assert counts["wall_collision"] == 2 and counts["freezing_timeout"] == 1 and sum(counts.values()) == 3


def test_rules_from_config_validate():
    assert FailureRules.from_cfg({"freeze_radius": 2}).freeze_radius == 2.0
    with pytest.raises(ConfigError, match=r"failures: unknown key\(s\) \[.bogus.\]; allowed: freeze_radius"):
        FailureRules.from_cfg({"bogus": 1})
    with pytest.raises(ConfigError, match="failures=3 is invalid; allowed: a mapping of freeze_radius"):
        FailureRules.from_cfg(3)
    with pytest.raises(ConfigError, match="0 < tail_fraction <= 1"):
        FailureRules.from_cfg({"tail_fraction": 0})
    with pytest.raises(ValueError, match="outcome='crash'"):
        classify_failure("crash", 0, line((0, 0), (1, 1), 5), far(6), RADIUS)
