"""Learning level A: the SSL ±0.1 rule, eq. 10 for USL/DRL, and the T-consecutive gate."""

from __future__ import annotations

import pytest

from nrnh_torchrl.nrnh.learning_level import LearningLevel, agreement, level_for


def test_step_rule_climbs_by_a_tenth_and_the_gate_needs_T_iterations_at_the_top():
    level = LearningLevel(rule="step", step=0.1, top=1.0, T=10)
    for _ in range(10):
        level.update(agree=True)
    assert level.value == 1.0 and level.run == 1 and not level.held
    for _ in range(8):
        level.update(agree=True)
    assert not level.held
    level.update(agree=True)
    assert level.held and level.converged_at == 19
    level.update(agree=False)
    assert level.value == pytest.approx(0.9) and level.run == 0 and not level.held
    assert level.converged_at == 19  # the first convergence is kept


def test_step_rule_is_clipped_at_zero_and_oscillation_is_the_std_of_A():
    level = LearningLevel(rule="step")
    level.update(agree=False)
    assert level.value == 0.0
    level.update(agree=True)
    assert level.oscillation == pytest.approx(0.05)


def test_loss_rule_is_one_minus_critic_loss_capped_below_one():
    level = LearningLevel(rule="loss", cap=0.999, top=0.99, T=2)
    assert level.update(critic_loss=0.0) == pytest.approx(0.999)
    assert level.update(critic_loss=3.0) == 0.0
    assert level.update(critic_loss=0.005) == pytest.approx(0.995)
    assert not level.held
    level.update(critic_loss=0.01)
    assert level.held
    with pytest.raises(ValueError, match="finite critic_loss"):
        level.update(critic_loss=float("nan"))


def test_agreement_tests_and_bad_settings():
    assert agreement({"quality_gap": 0.04}, "quality", 0.05)
    assert not agreement({"quality_gap": 0.06}, "quality", 0.05)
    assert agreement({"action_agreement": 1.0}, "action", 0.0)
    # 31 of 32: not the whole batch, but enough for a 0.9 fraction
    assert not agreement({"action_agreement": 31 / 32}, "action", 0.0)
    assert agreement({"action_agreement": 31 / 32}, "action", 0.0, action_fraction=0.9)
    with pytest.raises(ValueError, match="action_fraction=0 is invalid"):
        agreement({"action_agreement": 1.0}, "action", 0.0, action_fraction=0)
    with pytest.raises(ValueError, match="agreement='q' is invalid"):
        agreement({}, "q", 0.05)
    with pytest.raises(ValueError, match="rule='x' is invalid"):
        LearningLevel(rule="x")
    with pytest.raises(ValueError, match="T=0 is invalid"):
        LearningLevel(T=0)
    with pytest.raises(ValueError, match="not known"):
        level_for({"rule": "loss", "tpo": 1})
    assert level_for({"rule": "loss", "top": 0.99, "T": 3, "stop": False}).T == 3


def test_state_round_trip():
    a = LearningLevel(rule="step")
    for agree in (True, True, False):
        a.update(agree=agree)
    b = LearningLevel(rule="step")
    b.load_state_dict(a.state_dict())
    assert b.state_dict() == a.state_dict()
