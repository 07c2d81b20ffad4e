"""The action-landscape probe replays failed evaluation episodes exactly and ranks a grid of actions by min Q."""

import json

import numpy as np
import pybullet as p
import pytest
import torch
from omegaconf import OmegaConf

from envs.sphere_nav.env import SphereNavEnv
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.pipeline import run
from nrnh_torchrl.evaluation.suite_run import run_suite
from nrnh_torchrl.evaluation.trajectories import load_trajectories
from nrnh_torchrl.studies.action_landscape import action_grid, cylinder_clearance, main, probe, report
from tests.conftest import TINY, compose_cfg


@pytest.fixture(scope="module")
def evaluated(tmp_path_factory):
    """A tiny SAC run on stage 1 and a trained_env evaluation of it in which every episode times out."""
    root = tmp_path_factory.mktemp("landscape")
    run(compose_cfg([*TINY, "env=spherenav_stage1", "reward=spherenav_curriculum", "logger=none"]),
        run_dir=root / "run")
    cfg = compose_cfg(["suite=trained_env", f"checkpoint={root / 'run'}", "workers=1", "episodes=3", "plots=false",
                       "env_params={max_steps:25}"], config_name="evaluate")
    result = run_suite(OmegaConf.to_container(cfg, resolve=True), root / "eval")
    return root / "eval", result


def test_grid_covers_every_heading_at_three_forces():
    grid = action_grid(8)
    assert grid.shape == (24, 2)
    assert torch.allclose(grid.norm(dim=-1), torch.tensor([0.25] * 8 + [0.5] * 8 + [1.0] * 8))
    assert torch.allclose(grid[8 + 2], torch.tensor([0.0, 0.5]), atol=1e-6)  # heading 2 of 8: +y
    with pytest.raises(ConfigError, match="directions=0 is invalid"):
        action_grid(0)


def test_replay_ends_where_the_evaluated_episode_ended(evaluated):
    folder, result = evaluated
    (config,) = result["configurations"]
    kinds = [e["failure"] for e in config["episodes"] if e["failure"] is not None]
    assert kinds, "the 25-step episodes should all have failed"
    kind = max(set(kinds), key=kinds.count)
    rows = probe(folder, kind, directions=8)
    trajectories = load_trajectories(config["trajectories"])
    ends = [r for r in rows if r["at"] == "end"]
    assert [r["episode"] for r in ends] == [e["index"] for e in config["episodes"] if e["failure"] == kind]
    for r in ends:
        # the state of the episode's last decision: one step before the recorded end
        positions = trajectories[r["episode"]].positions
        assert len(positions) == config["episodes"][r["episode"]]["length"] + 1
        assert np.allclose(r["position"], positions[-2][:2], atol=1e-3)
        assert not np.allclose(r["position"], positions[0][:2], atol=1e-3)
    # the numbers at each state: tests/evaluation/test_critic_guided.py checks them against the twin critics
    for r in rows:
        assert r["goal_distance"] == pytest.approx(float(np.hypot(8.0 - r["position"][0], 8.0 - r["position"][1])),
                                                   abs=1e-3)  # stage 1's goal is (0.8 A, 0.8 A)
        assert 0.0 < r["clearance"] <= 10.0
        assert r["cylinder_clearance"] is not None  # stage 1 has one moving cylinder
    assert [r["at"] for r in rows] == ["start", "end"] * len(ends)
    paths = report(folder, kind, directions=8)
    text = paths["markdown"].read_text()
    assert f"# Action landscape of the {kind} episodes" in text
    assert "The actor's action is the one the evaluated policy took (deterministic actions)" in text
    assert "moving-cylinder clearance (m), median" in text


def test_cylinder_clearance_is_measured_to_the_cylinder_where_pybullet_has_it():
    env = SphereNavEnv(stage=1)
    try:
        _, info = env.reset(seed=4)
        for _ in range(30):
            _, _, done, cut, info = env.step(np.array([0.3, -0.2], dtype=np.float32))
            assert not (done or cut)
        (body,), (cylinder,) = env.cylinder_bodies, env.layout.cylinders
        x, y, _ = p.getBasePositionAndOrientation(body, physicsClientId=env._sim.id)[0]
        expected = float(np.hypot(x - info["position"][0], y - info["position"][1])) - cylinder.radius
        assert cylinder_clearance(env, info["position"]) == pytest.approx(expected, abs=1e-6)
    finally:
        env.close()
    still = SphereNavEnv(stage=1, n_dynamic=0)
    try:
        _, info = still.reset(seed=4)
        assert cylinder_clearance(still, info["position"]) is None
    finally:
        still.close()


def test_bad_input_is_named(evaluated, tmp_path, capsys):
    folder, _ = evaluated
    assert main([str(folder), "--failure", "sleeping"]) == 2
    assert "failure='sleeping' is invalid; allowed: wall_collision" in capsys.readouterr().err
    assert main([str(tmp_path)]) == 2
    assert "has no results.json" in capsys.readouterr().err
    other = json.loads((folder / "results.json").read_text())
    other["suite"] = "zero_shot"
    (tmp_path / "results.json").write_text(json.dumps(other))
    assert main([str(tmp_path)]) == 2
    assert "reads a suite=trained_env result" in capsys.readouterr().err
