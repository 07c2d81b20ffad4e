"""Scene measures of re-test episodes (evaluation/scene_geometry.py) and hard_episodes --scenes."""

import json

import numpy as np
import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.core.checkpoint import FORMAT_VERSION
from nrnh_torchrl.core.envs import make_gym_env
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.batched import episode_seeds
from nrnh_torchrl.studies.hard_episodes import collect, scene_groups
from nrnh_torchrl.studies.scene_geometry import box_across, scene_rows
from tests.conftest import CONF
from tests.studies.test_retest_paired import _run

STAGE1 = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))


@pytest.mark.parametrize("center, half, radius, expected", [
    ((5.0, 0.3), (0.1, 0.1), 0.25, True),    # 0.2 m from the line
    ((5.0, 1.0), (0.1, 0.1), 0.25, False),   # 0.9 m from it
    ((11.0, 0.0), (0.5, 0.5), 0.25, False),  # beyond the goal, 0.5 m past its end
    ((10.6, 0.0), (0.4, 0.4), 0.25, True),   # its face 0.2 m past the goal
])
def test_box_across_the_line(center, half, radius, expected):
    assert box_across((0.0, 0.0), (10.0, 0.0), center, half, radius) is expected


def test_scene_rows_rebuild_each_episodes_start_and_boxes():
    rows = scene_rows(STAGE1, None, 123, 6)
    env = make_gym_env(STAGE1, None)
    for row, seed in zip(rows, episode_seeds(123, 6), strict=True):
        _, info = env.reset(seed=seed)
        assert row["start_clearance"] == pytest.approx(info["min_lidar"])
        start, goal = info["position"], env.unwrapped.config.goal_xy
        assert row["start_goal_distance"] == pytest.approx(float(np.hypot(*(np.asarray(goal) - start))), rel=1e-5)
        radius = env.unwrapped.config.robot_radius
        assert row["box_across"] == any(box_across(start, goal, b.center, b.half_extents, radius)
                                        for b in env.unwrapped.layout.boxes)
    env.close()
    assert {r["box_across"] for r in scene_rows(STAGE1, None, 5, 40)} == {True, False}


def test_scene_rows_refuse_other_envs():
    pendulum = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "gym_pendulum.yaml"))
    with pytest.raises(ConfigError, match="scene geometry needs a SphereNav env"):
        scene_rows(pendulum, None, 1, 2)


def test_scene_groups_read_the_env_from_the_checkpoint(tmp_path):
    ckpt = tmp_path / "ckpt.pt"
    torch.save({"format": FORMAT_VERSION, "config": {"env": STAGE1, "reward": None}}, ckpt)
    for seed, outcomes in ((1, "ttss"), (2, "tsss")):
        _run(tmp_path / "a", f"s{seed}", seed, {50: outcomes}, final=50, config_seed=77)
        path = tmp_path / "a" / f"s{seed}" / "eval" / "retest" / "50" / "results.json"
        path.write_text(json.dumps(json.loads(path.read_text()) | {"checkpoint": str(ckpt)}))
    runs = collect([tmp_path / "a"])
    groups = scene_groups(runs, [2, 1, 0, 0], half=1)
    assert [(g["group"], g["episodes"]) for g in groups] == [
        ("failed by at least half", 2), ("never failed", 2)]
    rows = scene_rows(STAGE1, None, 77, 4)
    assert groups[1]["box_across"] == (rows[2]["box_across"] + rows[3]["box_across"]) / 2
