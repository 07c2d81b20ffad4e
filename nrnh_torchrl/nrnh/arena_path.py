"""The NRNH-AR paper's Fig. 8: the path a trained car agent drives in an arena, from above.

One deterministic episode of a saved tri-fold agent (CNN2 in the loop where the run had it) from its env's seeded
start: the car's pose after every macro action, the arena's walls and blocks, the target cube, and where the car
ended (target found or not). ``path`` records it; ``plot_path`` draws it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import torch

from nrnh_torchrl.core.envs import gym_unwrapped
from nrnh_torchrl.evaluation.rollout import map_episodes
from nrnh_torchrl.nrnh.trifold import saved_agent


def agent_path(state: Mapping, cnn2: Path | None, seed: int, max_steps: int = 1000) -> dict:
    """One deterministic episode of the agent from ``seed``: poses (x, y, θ) from the start, the blocks (centre,
    half-extents), the target and the arena size, and whether the target was found."""
    with saved_agent(state, cnn2, seed) as (env, policy):
        car = gym_unwrapped(env)
        blocks = []

        def play(e: object) -> object:
            start = e.reset()
            blocks.extend(car.blocks)  # where the episode's blocks stand at its start
            return e.rollout(max_steps, policy=policy, break_when_any_done=True, auto_reset=False, tensordict=start,
                             auto_cast_to_device=False)

        td = map_episodes(env, 1, seed, play)[0]
        poses = torch.cat([td["pose"][:1], td["next", "pose"]]).numpy()
        return {
            "poses": poses[:, :3].tolist(),
            "actions": [car.action_name(int(i)) for i in td["next", "action_index"].reshape(-1).tolist()],
            "blocks": [{"center": list(b.center), "half": list(b.half)} for b in blocks],
            "target": td["next", "target_position"][-1].tolist(),
            "arena_size": float(car.layout.arena_size),
            "found": bool(td["next", "success"][-1]),
            "steps": int(td.shape[0]),
            "layout": car.layout.name,
        }


def plot_path(path: Mapping, out: Path, title: str) -> Path:
    """Top view of :func:`agent_path`'s episode: walls, blocks, target, the path with a marker per step."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    a = path["arena_size"]
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.add_patch(Rectangle((0, 0), a, a, fill=False, lw=2, color="black"))
    for b in path["blocks"]:
        (cx, cy), (hx, hy) = b["center"], b["half"]
        ax.add_patch(Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color="dimgray"))
    tx, ty = path["target"]
    ax.add_patch(Rectangle((tx - 0.03, ty - 0.03), 0.06, 0.06, color="tab:red", label="target"))
    xy = np.asarray(path["poses"])[:, :2]
    ax.plot(xy[:, 0], xy[:, 1], "-o", ms=3, color="tab:blue", label=f"path ({path['steps']} macro actions)")
    ax.plot(*xy[0], "s", ms=8, color="tab:green", label="start")
    theta = path["poses"][0][2]
    ax.arrow(xy[0, 0], xy[0, 1], 0.12 * np.cos(theta), 0.12 * np.sin(theta), width=0.01, color="tab:green")
    ax.plot(*xy[-1], "*", ms=12, color="tab:orange", label="found the target" if path["found"] else "end")
    ax.set_xlim(-0.05, a + 0.05)
    ax.set_ylim(-0.05, a + 0.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
