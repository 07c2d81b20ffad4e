"""UR3 goal reaching (paper §4): six discrete ±5 mm TCP moves, reached by inverse kinematics, towards a target.

The arm is kinematic: each move is solved by damped least squares on the DH model (tool orientation held), the
joints are set in PyBullet and the TCP is read back from the URDF model, so a wrong URDF or a poor IK solution
shows up in the reward. A move the IK cannot reach leaves the arm where it is and is reported
(``info["unreachable"]``); a move that leaves A_search ends the episode (``info["out_of_bounds"]``, also reported
as ``collision``: A_search is the paper's collision-free area). The paper learns one target at a time, so by
default the target is drawn once from ``target_seed`` and kept for every episode (and for the evaluation env).
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as p

from envs.sim.client import PhysicsClient
from envs.sim.episode_guard import EpisodeGuard
from envs.ur3.kinematics import UR3_HOME, DHChain, pose_at, solve_ik, walk_to
from envs.ur3.reward import StepOutcome, UR3Reward
from envs.ur3.workspace import SEARCH_CENTRE, SEARCH_SIZE, START, TARGET_CENTRE, TARGET_SIZE, Box, Lattice

URDF = Path(__file__).resolve().parents[1] / "assets" / "ur3.urdf"
TCP_LINK = 6  # the fixed tool0 link after the six revolute joints
# action index -> unit TCP direction: +X, -X, +Y, -Y, +Z, -Z (the paper's a_t = 0..5)
DIRECTIONS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
OBS_MODES = ("position", "cell")
POSITION_OBS = ("relative", "absolute", "both")
TARGET_MODES = ("fixed", "per_episode")


def _choice(name: str, value: str, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ValueError(f"{name}={value!r} is invalid; allowed: {', '.join(allowed)}")
    return value


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
        raise ValueError(f"{name}={value!r} is invalid; allowed: a number > 0")
    return float(value)


class UR3ReachEnv(EpisodeGuard, gym.Env):
    """Reach a target with the UR3's TCP in ``max_steps`` axis-aligned moves of ``step_size`` metres."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        step_size: float = 0.005,
        max_steps: int = 100,
        obs: str = "position",
        position_obs: str = "relative",
        terminate_on_reach: bool = False,
        success_pct: float = 5.0,
        search_centre: Sequence[float] = SEARCH_CENTRE,
        search_size: Sequence[float] = SEARCH_SIZE,
        target_centre: Sequence[float] = TARGET_CENTRE,
        target_size: Sequence[float] = TARGET_SIZE,
        start: Sequence[float] = START,
        target: Sequence[float] | None = None,
        target_seed: int = 0,
        target_mode: str = "fixed",
        reward: Mapping[str, Mapping[str, Any]] | None = None,
        episode_log: str | None = None,
    ) -> None:
        self.step_size = _positive("step_size", step_size)
        if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
            raise ValueError(f"max_steps={max_steps!r} is invalid; allowed: an integer >= 1")
        self.max_steps = max_steps
        self.obs_mode = _choice("obs", obs, OBS_MODES)
        self.position_obs = _choice("position_obs", position_obs, POSITION_OBS)
        self.target_mode = _choice("target_mode", target_mode, TARGET_MODES)
        if self.obs_mode == "cell" and self.target_mode != "fixed":
            raise ValueError("obs='cell' needs target_mode='fixed': the cell index does not say where the target is")
        self.terminate_on_reach = bool(terminate_on_reach)
        self.success_pct = _positive("success_pct", success_pct)
        self.search = Box.of("search", search_centre, search_size)
        self.target_box = Box.of("target", target_centre, target_size)
        if not self.search.contains_box(self.target_box):
            raise ValueError(f"A_target (centre {list(target_centre)}, size {list(target_size)}) must lie inside "
                             f"A_search (centre {list(search_centre)}, size {list(search_size)})")
        self.start = np.asarray(start, dtype=float)
        if self.start.shape != (3,) or not self.search.contains(self.start):
            raise ValueError(f"start={start!r} is invalid; allowed: a point (x, y, z) inside A_search "
                             f"[{self.search.low.tolist()}, {self.search.high.tolist()}]")
        self.reward_fn = UR3Reward(reward)
        self.reward_term_names = self.reward_fn.names
        self.chain = DHChain()
        home = walk_to(self.chain, np.array(UR3_HOME), self.start)
        if not home.ok:
            raise ValueError(f"start={start!r} is not reachable by the UR3 with the tool pointing down")
        self.start_q = home.q
        self.orientation = self.chain.fk(self.start_q)[:3, :3]
        self.fixed_target = self._fixed_target(target, target_seed)
        self.lattice = Lattice(self.search, self.start, self.step_size)
        self.action_space = gym.spaces.Discrete(len(DIRECTIONS))
        if self.obs_mode == "cell":
            self.observation_space = gym.spaces.Discrete(self.lattice.n)
        else:
            dim = 3 if self.position_obs == "relative" else 6
            self.observation_space = gym.spaces.Box(-2.0, 2.0, shape=(dim,), dtype=np.float32)
        self._log_template = episode_log
        self._log_path: Path | None = None
        self._created = time.perf_counter()
        self._episodes = 0
        self._client = PhysicsClient()
        self._arm = p.loadURDF(str(URDF), useFixedBase=True, physicsClientId=self._client.id)
        self._set_joints(self.start_q)
        self.target = self.fixed_target if self.fixed_target is not None else self.target_box.centre.copy()

    # ------------------------------------------------------------------ set-up helpers
    def _fixed_target(self, target: Sequence[float] | None, target_seed: int) -> np.ndarray | None:
        if self.target_mode != "fixed":
            return None
        if target is None:
            return self.target_box.sample(np.random.default_rng(int(target_seed)))
        arr = np.asarray(target, dtype=float)
        if arr.shape != (3,) or not self.search.contains(arr) or np.allclose(arr, self.start):
            raise ValueError(f"target={target!r} is invalid; allowed: a point inside A_search other than start")
        return arr

    def _set_joints(self, q: np.ndarray) -> None:
        cid = self._client.id
        for j, angle in enumerate(q):
            p.resetJointState(self._arm, j, float(angle), physicsClientId=cid)
        self._q = np.array(q, dtype=float)

    def tcp_position(self) -> np.ndarray:
        """The TCP position measured on the PyBullet model (metres)."""
        state = p.getLinkState(self._arm, TCP_LINK, computeForwardKinematics=True, physicsClientId=self._client.id)
        return np.array(state[4], dtype=float)

    # ------------------------------------------------------------------ gymnasium API
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[Any, dict]:
        self._guard_reset()
        super().reset(seed=seed)
        if seed is not None and self._log_template and self._log_path is None:
            self._log_path = Path(self._log_template.format(seed=seed))
            self._log_path.parent.mkdir(parents=True, exist_ok=True)
        if self.target_mode == "per_episode":
            self.target = self.target_box.sample(self.np_random)
        self._set_joints(self.start_q)
        self._cmd = self.start.copy()
        self._tcp = self.tcp_position()
        self.initial_distance = float(np.linalg.norm(self._tcp - self.target))
        self._distance = self.initial_distance
        self._steps = 0
        self._return = 0.0
        self._term_sums = np.zeros(len(self.reward_term_names))
        self._path = [self._tcp.copy()]
        flags = {"success": False, "out_of_bounds": False, "unreachable": False}
        return self._observation(), self._info(flags)

    def step(self, action: int) -> tuple[Any, float, bool, bool, dict]:
        self._guard_step()
        if not self.action_space.contains(action):
            raise ValueError(f"action={action!r} is invalid; allowed: an integer in 0..{self.action_space.n - 1}")
        commanded = self._cmd + self.step_size * DIRECTIONS[int(action)]
        out_of_bounds = not self.search.contains(commanded)
        ik = solve_ik(self.chain, pose_at(self.orientation, commanded), self._q)
        unreachable = not ik.ok
        if ik.ok:
            self._set_joints(ik.q)
            self._cmd = commanded
        previous = self._distance
        self._tcp = self.tcp_position()
        self._distance = float(np.linalg.norm(self._tcp - self.target))
        self._steps += 1
        outcome = StepOutcome(previous, self._distance, self.initial_distance, out_of_bounds, unreachable)
        reward, terms = self.reward_fn(outcome)
        self._return += reward
        self._term_sums += np.fromiter(terms.values(), dtype=float, count=len(terms))
        self._path.append(self._tcp.copy())
        success = not out_of_bounds and outcome.delta_pct <= self.success_pct
        terminated = out_of_bounds or (self.terminate_on_reach and success)
        truncated = not terminated and self._steps >= self.max_steps
        if terminated or truncated:
            self._write_episode(success, out_of_bounds)
        flags = {"success": success, "out_of_bounds": out_of_bounds, "unreachable": unreachable}
        self._end_step(terminated, truncated)
        return self._observation(), float(reward), terminated, truncated, self._info(flags)

    def close(self) -> None:
        self._guard_close()
        self._client.close()

    # ------------------------------------------------------------------ observation, info, episode log
    def _observation(self) -> Any:
        if self.obs_mode == "cell":
            return self.lattice.index(self._cmd)
        rel = self.target - self._tcp
        parts = {"relative": (rel,), "absolute": (self._tcp, self.target), "both": (self._tcp, rel)}
        return np.concatenate(parts[self.position_obs]).astype(np.float32)

    def _info(self, flags: dict[str, bool]) -> dict[str, Any]:
        return {
            "success": np.bool_(flags["success"]),
            "collision": np.bool_(flags["out_of_bounds"]),
            "out_of_bounds": np.bool_(flags["out_of_bounds"]),
            "unreachable": np.bool_(flags["unreachable"]),
            "delta_pct": np.float64(100.0 * self._distance / self.initial_distance),
            "distance": np.float64(self._distance),
            "tcp": self._tcp.copy(),
            "target": np.asarray(self.target, dtype=float).copy(),
            "episode_reward_terms": self._term_sums.copy(),
        }

    def _write_episode(self, success: bool, out_of_bounds: bool) -> None:
        """Append the finished episode's TCP path to the JSON-lines log (for the Table 3 report)."""
        self._episodes += 1
        if self._log_path is None:
            return
        path = np.round(np.array(self._path), 6)
        delta = np.linalg.norm(path - self.target, axis=1) / self.initial_distance * 100.0
        record = {
            "episode": self._episodes,
            "wall_s": round(time.perf_counter() - self._created, 3),
            "steps": self._steps,
            "return": self._return,
            "success": success,
            "out_of_bounds": out_of_bounds,
            "target": np.round(self.target, 6).tolist(),
            "path": path.tolist(),
            "delta_pct": np.round(delta, 4).tolist(),
        }
        with open(self._log_path, "a") as fh:
            fh.write(json.dumps(record) + "\n")
