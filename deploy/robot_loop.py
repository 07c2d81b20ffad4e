"""On-robot decision loop for the files written by ``python -m nrnh_torchrl.export``: numpy + onnxruntime only.

No torch, torchrl or project import: copy this file and the export folder to the robot, ``pip install numpy
onnxruntime`` (or ``pip install .[deploy]``) and fill in the three functions marked ROBOT (sensors, motors).

Car (NRNH-AR): each step reads the front ultrasonic distance; when it is below the obstacle threshold the camera
takes three views [left, front, right] and ``car_decision.onnx`` (CNN2 → actor) decides, otherwise
``car_actor.onnx`` decides on ``[distance, 1, 0, 0, 0, 0]`` (collision case 0: free ahead). The action in [-1, 1]
is cut into 4 equal bins → forward / left / right / back. ``car_target.onnx`` (CNN1), when exported, says whether
the target is in a view. SphereNav: ``policy.onnx`` maps the raw 31-float observation to the 2-D action.

Run ``python robot_loop.py <export dir> --check`` to make one decision on zero inputs without a robot.
"""

from __future__ import annotations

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


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[2] == "--check":
        print(check(sys.argv[1]))
    elif len(sys.argv) == 2:
        car_loop(sys.argv[1])
    else:
        print("usage: python robot_loop.py <export dir> [--check]", file=sys.stderr)
        sys.exit(2)
