"""Each reward term on crafted states, the weighted sum, and the thesis reward variants."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from envs.sim.client import TIMESTEP
from envs.sphere_nav.presets import REWARDS
from envs.sphere_nav.rewards import TERMS, RewardState, WeightedReward, build_term
from tests.conftest import compose_cfg

CONF = Path(__file__).resolve().parents[3] / "conf" / "reward"


def state(**kw):
    return RewardState(**kw)


def term(name, **params):
    return build_term(name, params)


def test_distance_progress_time():
    s = state(distance=2.0, previous_distance=2.3)
    assert term("distance")(s) == -2.0
    assert term("progress")(s) == pytest.approx(0.3)
    assert term("progress", clip=[0.0, 0.2])(s) == pytest.approx(0.2)
    assert term("progress", clip=[0.0, 0.5])(state(distance=2.3, previous_distance=2.0)) == 0.0
    assert term("time")(s) == -1.0


def test_control_norms():
    s = state(action_x=0.6, action_y=0.8)
    assert term("control")(s) == pytest.approx(-1.0)
    assert term("control", norm="l2")(state(action_x=0.3, action_y=0.4)) == pytest.approx(-0.5)
    assert term("control", norm="squared")(state(action_x=0.3, action_y=0.4)) == pytest.approx(-0.25)


def test_safety_normalised_and_not():
    inside = state(min_lidar=0.45)
    assert term("safety", margin=0.9, power=2)(inside) == pytest.approx(-0.25)
    assert term("safety", margin=0.6, power=1, normalize=False)(inside) == pytest.approx(-0.15)
    assert term("safety", margin=0.9, power=2)(state(min_lidar=0.95)) == 0.0


def test_alignment_uses_unit_vectors_and_is_zero_at_rest():
    s = state(velocity_x=0.0, velocity_y=3.0, goal_dir_x=math.sqrt(0.5), goal_dir_y=math.sqrt(0.5))
    assert term("alignment")(s) == pytest.approx(math.sqrt(0.5))
    back = state(velocity_x=-2.0, goal_dir_x=1.0)
    assert term("alignment")(back) == pytest.approx(-1.0)
    assert term("alignment", clip=[-0.5, 1.0])(back) == pytest.approx(-0.5)
    assert term("alignment")(state(goal_dir_x=1.0)) == 0.0


def test_alignment_min_speed_withholds_the_bonus_from_a_near_still_robot():
    creeping = state(velocity_x=0.1, goal_dir_x=1.0)
    assert term("alignment")(creeping) == pytest.approx(1.0)
    assert term("alignment", min_speed=0.16)(creeping) == 0.0
    assert term("alignment", min_speed=0.16)(state(velocity_x=0.2, goal_dir_x=1.0)) == pytest.approx(1.0)


def test_best_stage1_preset_gates_alignment_at_the_stall_speed():
    """The preset's speed is the stall term's distance per env step: the bonus stops where the stall penalty starts."""
    cfg = compose_cfg(["+experiment=stage1_best"])
    terms = cfg.reward.terms
    step_s = cfg.env.params.substeps * TIMESTEP  # the 20 Hz env this preset trains on
    assert terms.alignment.min_speed == pytest.approx(terms.stall.threshold / step_s)
    assert cfg.algo.n_step == 2 and terms.alignment.weight == 0.4


def test_slow_stall_goal_shaping():
    s = state(velocity_x=2.0, min_lidar=0.55, step_displacement=0.001, distance=1.0)
    assert term("slow", margin=1.1)(s) == pytest.approx(-2.0 * 0.55 / 1.1)
    assert term("slow", margin=1.1, normalize=False)(s) == pytest.approx(-2.0 * 0.55)
    assert term("slow")(state(velocity_x=2.0, min_lidar=1.2)) == 0.0
    assert term("stall")(s) == -1.0
    assert term("stall")(state(step_displacement=0.01)) == 0.0
    assert term("goal_shaping")(s) == pytest.approx(1.0 - math.tanh(1.0))
    assert term("goal_shaping", kind="inverse")(s) == pytest.approx(0.5)


def test_terminal_pays_the_outcome():
    t = term("terminal", success=220, collision=-180, timeout=-5)
    assert t(state(success=True)) == 220.0
    assert t(state(collision=True)) == -180.0
    assert t(state(timeout=True)) == -5.0
    assert t(state()) == 0.0


def test_weighted_sum_and_order():
    reward = WeightedReward(
        {"time": {"weight": 0.015}, "distance": {"weight": 0.1}, "stall": {"weight": 0.0}}
    )
    out = np.zeros(3)
    total = reward(state(distance=4.0), out)
    assert reward.names == ("time", "distance", "stall")
    assert out.tolist() == pytest.approx([-0.015, -0.4, 0.0])
    assert total == pytest.approx(-0.415)


@pytest.mark.parametrize(
    "terms, match",
    [
        ({"speed": {"weight": 1.0}}, "unknown reward term 'speed'; allowed: distance"),
        (
            {"safety": {"weight": 1.0, "radius": 2}},
            r"unknown parameter\(s\) \['radius'\]; allowed: weight, margin",
        ),
        ({"time": {"weight": 1.0, "x": 1}}, "it takes only a weight"),
        ({"time": {}}, "expected"),
        ({"time": {"weight": "a"}}, "weight='a'"),
        ({"control": {"weight": 1.0, "norm": "l1"}}, "norm='l1' is invalid; allowed: squared, l2"),
        ({"progress": {"weight": 1.0, "clip": [1.0, 0.0]}}, "low > high"),
        ({"safety": {"weight": 1.0, "margin": -1}}, "margin=-1"),
    ],
)
def test_bad_terms_are_named(terms, match):
    with pytest.raises(ValueError, match=match):
        WeightedReward(terms)


@pytest.mark.parametrize("variant", sorted(REWARDS))
def test_yaml_variants_match_python_and_build(variant):
    cfg = yaml.safe_load((CONF / f"spherenav_{variant}.yaml").read_text())
    assert cfg["name"] == f"spherenav_{variant}"
    assert cfg["terms"] == REWARDS[variant]
    reward = WeightedReward(cfg["terms"])
    assert set(reward.names) <= set(TERMS)


def test_thesis_weights():
    cur = REWARDS["curriculum"]
    assert cur["progress"]["weight"] == 12.0 and cur["goal_shaping"]["weight"] == 0.25
    assert cur["terminal"]["success"] == 220.0 and cur["terminal"]["collision"] == -180.0
    assert REWARDS["controlled"]["slow"]["normalize"] is False
    assert REWARDS["refined"]["terminal"]["timeout"] == -5.0
