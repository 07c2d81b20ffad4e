"""Top-view GIF of a saved evaluation episode: the robot, its path and the moving cylinders, step by step.

For the README and wandb: ``python -m nrnh_torchrl.evaluation.animate <trajectories.npz> --episode 3``.
Drawn from the recorded trajectory (no simulator needed), every ``every``-th step.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.patches import Circle

from nrnh_torchrl.evaluation.plots import draw_arena, pick_episodes, plt, recorded_runs
from nrnh_torchrl.evaluation.trajectories import Trajectory, load_trajectories

ROBOT_RADIUS = 0.25


def animate_episode(t: Trajectory, path: Path, every: int = 5, fps: int = 20, title: str = "") -> Path:
    """Write a GIF of one trajectory; a frame per ``every`` steps plus the last one."""
    if every < 1:
        raise ValueError(f"every={every!r} is invalid; allowed: an integer >= 1")
    fig, ax = plt.subplots(figsize=(4, 4))
    draw_arena(ax, t)
    cylinders = [ax.add_patch(Circle((0, 0), r, color="tab:cyan", alpha=0.7)) for r in t.cylinder_radii]
    (trail,) = ax.plot([], [], color="tab:blue", lw=1.0)
    robot = ax.add_patch(Circle(tuple(t.positions[0]), ROBOT_RADIUS, color="tab:blue"))
    label = ax.set_title(title, fontsize=8)
    last = len(t.positions) - 1
    steps = list(range(0, last, every)) + [last]

    def frame(k: int) -> list:
        for patch, xy in zip(cylinders, t.cylinders[k], strict=True):
            patch.center = tuple(xy)
        trail.set_data(t.positions[: k + 1, 0], t.positions[: k + 1, 1])
        robot.center = tuple(t.positions[k])
        label.set_text(f"{title}  step {k}/{last}".strip())
        return [*cylinders, trail, robot, label]

    anim = FuncAnimation(fig, frame, frames=steps, blit=False)
    path.parent.mkdir(parents=True, exist_ok=True)
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path


def suite_gifs(result: Mapping, out_dir: Path, per_config: int) -> list[Path]:
    """GIFs of the first ``per_config`` picked episodes (failure kinds first) of every configuration."""
    paths = []
    for name, m in recorded_runs(result):
        if not m.get("trajectories"):
            continue
        trajs = load_trajectories(Path(m["trajectories"]))
        for i in pick_episodes(m["episodes"], per_config):
            kind = m["episodes"][i]["failure"] or "success"
            paths.append(animate_episode(trajs[i], Path(out_dir) / "plots" / f"anim_{name}_ep{i}.gif",
                                         title=f"{name} ep {i} ({kind})"))
    return paths


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trajectories", type=Path, help="a trajectories/<config>.npz of an evaluate.py run")
    parser.add_argument("--episode", type=int, default=0)
    parser.add_argument("--every", type=int, default=5, help="draw every n-th step")
    parser.add_argument("--fps", type=int, default=20)
    parser.add_argument("--out", type=Path, default=None, help="GIF path (default: beside the .npz)")
    args = parser.parse_args(argv)
    if not args.trajectories.is_file():
        print(f"error: {args.trajectories} does not exist", file=sys.stderr)
        return 2
    trajs = load_trajectories(args.trajectories)
    if not 0 <= args.episode < len(trajs):
        print(f"error: --episode {args.episode} is invalid; allowed: 0..{len(trajs) - 1}", file=sys.stderr)
        return 2
    out = args.out or args.trajectories.with_name(f"{args.trajectories.stem}_ep{args.episode}.gif")
    animate_episode(trajs[args.episode], out, args.every, args.fps, f"{args.trajectories.stem} ep {args.episode}")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
