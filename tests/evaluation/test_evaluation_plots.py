"""Trajectory files round-trip; figures and GIFs are drawn from them; episodes are picked failure kinds first."""

import numpy as np
from PIL import Image

from nrnh_torchrl.evaluation.animate import animate_episode
from nrnh_torchrl.evaluation.plots import pick_episodes, trajectory_plot
from nrnh_torchrl.evaluation.trajectories import Trajectory, load_trajectories, save_trajectories


def crafted(steps, hit=0):
    pos = np.linspace([1.0, 1.0], [8.0, 8.0], steps + 1, dtype=np.float32)
    cyl = np.stack([np.linspace([5.0, 2.0], [5.0, 8.0], steps + 1)] * 2, axis=1).astype(np.float32)
    return Trajectory(positions=pos, goal_distance=np.linspace(10, 0.4, steps + 1, dtype=np.float32), hit=hit,
                      arena_size=10.0, goal=np.array([8.0, 8.0], dtype=np.float32), success_radius=0.55,
                      boxes=np.array([[3.0, 6.0, 0.5, 0.8]], dtype=np.float32),
                      cylinder_radii=np.array([0.4, 0.5], dtype=np.float32), cylinders=cyl)


def test_save_load_round_trip(tmp_path):
    trajs = [crafted(20), crafted(7, hit=3)]
    back = load_trajectories(save_trajectories(tmp_path / "t.npz", trajs))
    assert len(back) == 2 and back[1].hit == 3 and back[0].arena_size == 10.0
    for a, b in zip(trajs, back, strict=True):
        assert np.array_equal(a.positions, b.positions) and np.array_equal(a.cylinders, b.cylinders)
        assert np.array_equal(a.boxes, b.boxes) and a.path_length == b.path_length
    assert abs(trajs[0].path_length - np.hypot(7, 7)) < 1e-4


def test_pick_episodes_prefers_one_of_each_failure_kind():
    eps = [{"index": 0, "failure": None}, {"index": 1, "failure": "wall_collision"},
           {"index": 2, "failure": "wall_collision"}, {"index": 3, "failure": "freezing_timeout"},
           {"index": 4, "failure": None}]
    assert pick_episodes(eps, 3) == [1, 3, 0]
    assert pick_episodes(eps, 10) == [1, 3, 0, 2, 4]


def test_trajectory_plot_and_gif(tmp_path):
    path = save_trajectories(tmp_path / "t.npz", [crafted(20), crafted(9, hit=2)])
    episodes = [{"index": 0, "outcome": "success", "failure": None, "length": 20, "path_length": 9.9},
                {"index": 1, "outcome": "collision", "failure": "static_collision", "length": 9, "path_length": 4.4}]
    png = trajectory_plot(path, episodes, [1, 0], tmp_path / "t.png", "crafted")
    assert Image.open(png).size[0] > 300
    gif = animate_episode(load_trajectories(path)[0], tmp_path / "a.gif", every=5, fps=10)
    with Image.open(gif) as im:
        assert im.n_frames == 5  # steps 0, 5, 10, 15 and the last (20)
