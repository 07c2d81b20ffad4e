"""Scripted car policies and the success ceiling of a layout (no learning, no torch).

Why: NRNH-AR's agents see little more than the ultrasonic reading and the collision case C_c, so a layout is
only a fair learning task if a policy of C_c can find the target within ``max_steps``. The ``reactive_left`` and
``reactive_right`` rules (drive ahead while free; when blocked turn towards a free side, the named one when both
are, back off when boxed in) are the ceiling a memoryless agent of C_c can be expected to reach;
``safe_random`` is what SSL pre-training does; ``random`` (uniform over the four actions) is where exploration
from scratch starts. ``left_first`` turns left when there is no previous action and follows ``reactive_right``
after: a policy of C_c and the one-hot last action the agents observe, which the pocket arena needs.
``python -m envs.car.scripted car_static_a`` prints each with Wilson intervals.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

import envs  # noqa: F401  (registers CarSearch-v0)
from envs.sim.wilson import Z95, wilson_interval

# C_c -> macro action of the reactive rules: free -> forward; [0 1 0] -> left (reactive_left) or right
# (reactive_right); [0 1 1] -> left; [1 1 0] -> right; [1 1 1] -> back.
REACTIVE = {0: "forward", 1: "left", 2: "left", 3: "right", 4: "back"}
# SSL's real actions (conf/pipeline/trifold.yaml, pipeline.ssl.safe_actions): one drawn at random per step.
SAFE = {0: ("forward",), 1: ("left", "right"), 2: ("left",), 3: ("right",), 4: ("back",)}
POLICIES = ("reactive_left", "reactive_right", "safe_random", "random", "left_first")

Policy = Callable[[dict, np.random.Generator], str]


def reactive_left(info: dict, rng: np.random.Generator) -> str:
    """Forward while free; turn to the free side when blocked (both free: left); back when boxed in."""
    return REACTIVE[int(info["collision_case"])]


def reactive_right(info: dict, rng: np.random.Generator) -> str:
    """As :func:`reactive_left`, but turn right when both sides are free."""
    case = int(info["collision_case"])
    return "right" if case == 1 else REACTIVE[case]


def safe_random(info: dict, rng: np.random.Generator) -> str:
    """What the SSL phase does: a random action among those that avoid the collision of this C_c."""
    options = SAFE[int(info["collision_case"])]
    return options[int(rng.integers(len(options)))]


def uniform(info: dict, rng: np.random.Generator) -> str:
    """Any of the four actions with equal chance."""
    return ("forward", "left", "right", "back")[int(rng.integers(4))]


def left_first(info: dict, rng: np.random.Generator) -> str:
    """Turn left at the start of an episode (no previous action), then :func:`reactive_right`."""
    return "left" if int(info["action_index"]) < 0 else reactive_right(info, rng)


def policy(name: str) -> Policy:
    """The scripted policy ``name``; ValueError naming the allowed ones otherwise."""
    table = {"reactive_left": reactive_left, "reactive_right": reactive_right, "safe_random": safe_random,
             "random": uniform, "left_first": left_first}
    if name not in table:
        raise ValueError(f"scripted policy {name!r} is not known; allowed: {', '.join(POLICIES)}")
    return table[name]


@dataclass(frozen=True)
class Ceiling:
    """Outcome of ``n`` episodes of one scripted policy on one layout."""

    policy: str
    n: int
    successes: int
    mean_steps_to_success: float

    @property
    def rate(self) -> float:
        return self.successes / self.n

    def wilson(self, z: float = Z95) -> tuple[float, float]:
        """The success rate's Wilson score interval (95 % by default)."""
        return wilson_interval(self.successes, self.n, z)


def run_scripted(name: str, layout: str, episodes: int, seed: int = 0, max_steps: int = 30,
                 **params: object) -> Ceiling:
    """Success of scripted policy ``name`` over ``episodes`` seeded episodes (views only as the env takes them)."""
    act = policy(name)
    env = gym.make("CarSearch-v0", layout=layout, max_steps=max_steps, views_in_obs=False, **params)
    names = list(env.unwrapped.config.actions)
    rng = np.random.default_rng(seed)
    wins, steps = 0, []
    try:
        for episode in range(episodes):
            _, info = env.reset(seed=seed * 100_003 + episode)
            for t in range(1, max_steps + 1):
                _, _, terminated, truncated, info = env.step(names.index(act(info, rng)))
                if terminated:
                    wins += 1
                    steps.append(t)
                if terminated or truncated:
                    break
    finally:
        env.close()
    return Ceiling(name, episodes, wins, float(np.mean(steps)) if steps else math.nan)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("layouts", nargs="+", help="layout names (envs/assets/layouts) or files")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--max-steps", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    print(f"{'layout':<22} {'policy':<9} {'success':>8}  {'95% Wilson':<14} {'steps to target':>15}   n")
    for layout in args.layouts:
        for name in POLICIES:
            c = run_scripted(name, layout, args.episodes, args.seed, args.max_steps)
            lo, hi = c.wilson()
            print(f"{layout:<22} {name:<9} {c.rate:>8.3f}  [{lo:.3f}, {hi:.3f}]  {c.mean_steps_to_success:>15.1f}"
                  f"   {c.n}")


if __name__ == "__main__":
    main()
