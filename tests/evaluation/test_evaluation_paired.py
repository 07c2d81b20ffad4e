"""Paired comparison of two agents on the same episodes: exact McNemar, episode matching, clear errors."""

import numpy as np
import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.paired import compare, main
from nrnh_torchrl.evaluation.stats import mcnemar_exact
from nrnh_torchrl.evaluation.trajectories import Trajectory, save_trajectories


@pytest.mark.parametrize("b, c, p", [(10, 5, 0.3017578125), (0, 6, 0.03125), (3, 3, 1.0), (0, 0, 1.0),
                                     (1, 0, 1.0), (12, 2, 0.0129394531)])
def test_mcnemar_exact_against_binomial_tails(b, c, p):
    assert mcnemar_exact(b, c) == pytest.approx(p, rel=1e-6)
    assert mcnemar_exact(c, b) == pytest.approx(p, rel=1e-6)


def test_mcnemar_rejects_negative_counts():
    with pytest.raises(ValueError, match=r"\(-1, 2\) are invalid"):
        mcnemar_exact(-1, 2)


def episode(start_x, outcome):
    """A 3-step episode from (start_x, 1); outcome 's' ends at the goal, 'c' on a box, 't' short of the goal."""
    end = {"s": 0.2, "c": 3.0, "t": 3.0}[outcome]
    return Trajectory(positions=np.array([[start_x, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0]], np.float32),
                      goal_distance=np.array([5.0, 4.0, 3.5, end], np.float32), hit=2 if outcome == "c" else 0,
                      arena_size=10.0, goal=np.array([8.0, 8.0], np.float32), success_radius=0.55,
                      boxes=np.array([[5.0, 5.0, 0.5, 0.5]], np.float32), cylinder_radii=np.zeros(0, np.float32),
                      cylinders=np.zeros((4, 0, 2), np.float32))


def write(root, name, outcomes, starts=None):
    starts = starts or list(range(len(outcomes)))
    save_trajectories(root / "trajectories" / f"{name}.npz", [episode(x, o) for x, o in zip(starts, outcomes)])
    return root


def test_compare_counts_discordant_episodes(tmp_path, capsys):
    a = write(tmp_path / "a", "ST1", "sscts")
    b = write(tmp_path / "b", "ST1", "stsss")
    write(a, "ST2", "ss")  # only in A: left out
    assert main([str(a), str(b)]) == 0
    row = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("| ST1"))
    # A solved 3 of 5, B 4 of 5; episode 1 only A, episodes 2 and 3 only B
    assert row == "| ST1 | 5 | 0.60 | 0.80 | 1 | 2 | 1.000 |"
    assert "ST2" not in (a / "paired.md").read_text()


def test_different_episodes_are_refused(tmp_path):
    a = write(tmp_path / "a", "ST1", "ss")
    b = write(tmp_path / "b", "ST1", "ss", starts=[0, 7])
    with pytest.raises(ConfigError, match="episode 1: A and B did not run the same episode"):
        compare(a, b)
    c = write(tmp_path / "c", "ST1", "sss")
    with pytest.raises(ConfigError, match="2 episodes in A, 3 in B"):
        compare(a, c)


def test_missing_or_unrelated_folders_fail_clearly(tmp_path, capsys):
    a = write(tmp_path / "a", "ST1", "s")
    assert main([str(a), str(tmp_path / "none")]) == 2
    assert "has no trajectories/ folder" in capsys.readouterr().err
    b = write(tmp_path / "b", "ZS-A1", "s")
    with pytest.raises(ConfigError, match="share no configuration"):
        compare(a, b)
