"""On-robot decision loop for the files written by ``python -m nrnh_torchrl.export``: numpy + onnxruntime only.

No torch, torchrl or project import: copy this file and the export folder to the robot, ``pip install numpy
onnxruntime`` (or ``pip install .[deploy]``) and fill in the three functions marked ROBOT (sensors, motors).

Car (NRNH-AR): each step reads the front ultrasonic distance; when it is below the obstacle threshold the camera
takes three views [left, front, right] and ``car_decision.onnx`` (CNN2 → actor) decides, otherwise
``car_actor.onnx`` decides on ``[distance, 1, 0, 0, 0, 0]`` (collision case 0: free ahead). The action in [-1, 1]
is cut into 4 equal bins → forward / left / right / back. ``car_target.onnx`` (CNN1), when exported, says whether
the target is in a view. SphereNav: ``policy.onnx`` maps the raw 31-float observation to the 2-D action.

Run ``python robot_loop.py <export dir> --check`` to make one decision on zero inputs without a robot, and
``python robot_loop.py <export dir> --sim 20 [--perturb '{"lidar_noise_m": 0.05, "action_delay_steps": 2}']``
to let the exported SphereNav policy drive 20 episodes of its training env in simulation (this repository's
``envs/``, gymnasium and PyBullet, still no torch), under the same perturbations as ``evaluate.py
suite=robustness`` (envs/perturb/config.py lists them).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import onnxruntime as ort

ACTION_NAMES = ("forward", "left", "right", "back")  # envs/car/actions.py order
OBSTACLE_THRESHOLD_M = 0.25  # front reading below this = blocked (conf/env/car_*.yaml obstacle_threshold)
TARGET_THRESHOLD = 0.5
N_CASES = 5


# ----------------------------------------------------------------------------- ROBOT: provide these three
def read_ultrasonic() -> float:
    """ROBOT: the front ultrasonic distance in metres."""
    raise NotImplementedError("read_ultrasonic(): the robot's ultrasonic driver goes here")


def capture_views() -> np.ndarray:
    """ROBOT: three grayscale views [left, front, right] as uint8 (3, H, W), H × W as exported (150 × 150)."""
    raise NotImplementedError("capture_views(): pan the servo camera left / front / right and grab three frames")


def drive(action_name: str) -> None:
    """ROBOT: run one macro action (forward, left, right, back) on the motors."""
    raise NotImplementedError(f"drive({action_name!r}): the robot's motor commands go here")


# ----------------------------------------------------------------------------- decisions
def session(path: str | Path) -> ort.InferenceSession:
    """One-thread CPU session (what the export timed)."""
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    opts.inter_op_num_threads = 1
    opts.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])


def action_to_command(value: float, n: int = len(ACTION_NAMES)) -> str:
    """Bin of ``value`` ∈ [-1, 1] among ``n`` equal bins → macro action name (1.0 falls in the last bin)."""
    if not np.isfinite(value):
        raise ValueError(f"action {value!r} is not finite; allowed: a number in [-1, 1]")
    index = min(int((value + 1.0) * 0.5 * n), n - 1) if value > -1.0 else 0
    return ACTION_NAMES[index]


class CarBrain:
    """The car's exported networks; :meth:`decide` is one decision."""

    def __init__(self, export_dir: str | Path) -> None:
        d = Path(export_dir)
        self.decision = session(d / "car_decision.onnx")
        self.actor = session(d / "car_actor.onnx")
        self.target = session(d / "car_target.onnx") if (d / "car_target.onnx").exists() else None
        # an actor trained with the previous macro action in its observation reads its one-hot as well
        self.uses_previous = "previous_action" in {i.name for i in self.decision.get_inputs()}

    def previous_one_hot(self, previous: str | None) -> np.ndarray:
        """One-hot of the macro action driven last (all zero before the first decision)."""
        x = np.zeros(len(ACTION_NAMES), dtype=np.float32)
        if previous is not None:
            x[ACTION_NAMES.index(previous)] = 1.0
        return x

    def decide(self, distance: float, views: np.ndarray | None, previous: str | None = None) -> tuple[float, str]:
        """(action value, macro action); ``views`` None = front free, so the actor alone decides; ``previous`` is
        the macro action driven last (read only by an actor trained with it)."""
        if views is None:
            x = np.zeros((1, 1 + N_CASES), dtype=np.float32)
            x[0, 0], x[0, 1] = distance, 1.0
            if self.uses_previous:
                x = np.concatenate([x, self.previous_one_hot(previous)[None]], axis=1)
            value = float(self.actor.run(None, {"actor_input": x})[0].reshape(-1)[0])
        else:
            feed = {"views": np.ascontiguousarray(views, dtype=np.uint8),
                    "distance": np.array([distance], dtype=np.float32)}
            if self.uses_previous:
                feed["previous_action"] = self.previous_one_hot(previous)
            value = float(self.decision.run(None, feed)[0].reshape(-1)[0])
        return value, action_to_command(value)

    def target_seen(self, views: np.ndarray) -> bool:
        """CNN1 on the three views: is the target in any of them (the episode's success)?"""
        if self.target is None:
            return False
        p = self.target.run(None, {"views": np.ascontiguousarray(views, dtype=np.uint8)})[0]
        return bool((p >= TARGET_THRESHOLD).any())


class SphereNavBrain:
    """``policy.onnx``: raw observation (31 floats) → action (2 floats in the action bounds)."""

    def __init__(self, export_dir: str | Path) -> None:
        self.policy = session(Path(export_dir) / "policy.onnx")

    def decide(self, observation: np.ndarray) -> np.ndarray:
        obs = np.asarray(observation, dtype=np.float32).reshape(1, -1)
        return self.policy.run(None, {"observation": obs})[0][0]


def car_loop(export_dir: str | Path, steps: int = 30) -> None:
    """The robot loop: sense → (views when blocked) → decide → drive, until the target is seen or ``steps`` end."""
    brain = CarBrain(export_dir)
    command = None
    for _ in range(steps):
        distance = read_ultrasonic()
        views = capture_views() if distance < OBSTACLE_THRESHOLD_M else None
        if views is not None and brain.target_seen(views):
            print("target found")
            return
        _, command = brain.decide(distance, views, command)
        drive(command)


def check(export_dir: str | Path) -> str:
    """One decision on zero inputs, without a robot: proves the files load and run here."""
    d = Path(export_dir)
    if (d / "policy.onnx").exists():
        return f"policy action {SphereNavBrain(d).decide(np.zeros(31, dtype=np.float32)).tolist()}"
    brain = CarBrain(d)
    shape = brain.decision.get_inputs()[0].shape
    value, command = brain.decide(0.1, np.zeros(shape, dtype=np.uint8))
    return f"car blocked decision {value:+.4f} -> {command}; free decision {brain.decide(1.0, None)[1]}"


def simulate(export_dir: str | Path, episodes: int, perturb: dict | None = None, seed: int = 0) -> dict:
    """Simulated mode: ``policy.onnx`` drives ``episodes`` episodes of the env it was exported from (its id and
    params in ``export_report.json``), with ``perturb`` applied by the env; returns the outcome counts."""
    import gymnasium as gym

    import envs  # noqa: F401  (registers the gymnasium ids)

    d = Path(export_dir)
    report = json.loads((d / "export_report.json").read_text())
    if "env_config" not in report:
        raise ValueError(f"{d / 'export_report.json'} names no env (a car export or an older one); --sim drives "
                         "SphereNav policies exported by python -m nrnh_torchrl.export")
    env_cfg = report["env_config"]
    params = {**env_cfg["params"], "perturb": perturb} if perturb else dict(env_cfg["params"])
    env = gym.make(env_cfg["id"], disable_env_checker=True, **params)
    brain = SphereNavBrain(d)
    counts = {"episodes": episodes, "success": 0, "collision": 0, "timeout": 0}
    try:
        for k in range(episodes):
            obs, _ = env.reset(seed=seed + k)
            while True:
                action = np.clip(brain.decide(obs), -1.0, 1.0)
                obs, _, terminated, truncated, info = env.step(action)
                if terminated or truncated:
                    outcome = "success" if info["success"] else "collision" if info["collision"] else "timeout"
                    counts[outcome] += 1
                    break
    finally:
        env.close()
    return counts


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="python robot_loop.py", description=__doc__.splitlines()[0])
    parser.add_argument("export_dir")
    parser.add_argument("--check", action="store_true", help="one decision on zero inputs, without a robot")
    parser.add_argument("--sim", type=int, metavar="EPISODES", help="drive the policy in simulation")
    parser.add_argument("--perturb", default=None, help="JSON mapping of perturbations for --sim")
    parser.add_argument("--seed", type=int, default=0, help="first episode seed for --sim")
    args = parser.parse_args(argv)
    if args.sim is not None:
        if args.sim < 1:
            print(f"error: --sim {args.sim} is invalid; allowed: a number of episodes >= 1", file=sys.stderr)
            return 2
        try:
            perturb = json.loads(args.perturb) if args.perturb else None
            print(json.dumps(simulate(args.export_dir, args.sim, perturb, args.seed)))
        except (ValueError, TypeError) as exc:  # json.JSONDecodeError is a ValueError
            message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            print(f"error: {message}", file=sys.stderr)
            return 2
        return 0
    if args.perturb is not None:
        print("error: --perturb applies to --sim only", file=sys.stderr)
        return 2
    if args.check:
        print(check(args.export_dir))
    else:
        car_loop(args.export_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
