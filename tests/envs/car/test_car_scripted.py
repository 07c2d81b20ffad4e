"""The scripted ceilings that say whether a car layout is a fair task for a memoryless agent of C_c."""

import pytest

from envs.car.scripted import Ceiling, policy, run_scripted


def test_table6_arena_is_solvable_by_a_memoryless_rule_and_not_by_chance():
    rule = run_scripted("reactive_right", "car_static_a", episodes=8, seed=3)
    assert rule.successes >= 7 and rule.mean_steps_to_success < 12
    maze = run_scripted("reactive_right", "car_maze_a", episodes=8, seed=3)
    assert maze.successes < rule.successes


def test_ceiling_interval_and_unknown_policy():
    c = Ceiling("random", 10, 0, float("nan"))
    lo, hi = c.wilson()
    assert lo == 0.0 and hi == pytest.approx(0.2775, abs=1e-3)
    with pytest.raises(ValueError, match="'greedy' is not known; allowed: reactive_left, reactive_right"):
        policy("greedy")


def test_the_pocket_traps_the_memoryless_rule_but_not_a_policy_of_its_last_action():
    for name in ("reactive_left", "reactive_right", "safe_random"):
        assert run_scripted(name, "car_pocket", episodes=3, seed=3).successes == 0, name
    found = run_scripted("left_first", "car_pocket", episodes=3, seed=3)
    assert found.successes == 3 and found.mean_steps_to_success < 12
