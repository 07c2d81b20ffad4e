"""UR3 kinematics from the standard Denavit–Hartenberg parameters (NumPy only).

The env moves the TCP in Cartesian steps and needs joint angles for each point; a damped least-squares
solver warm-started from the current joints stays on one IK branch, which a closed-form solver would
have to pick by hand. The same model executes paths for the timing in ``nrnh_torchrl.ur3.smoothing``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# Standard DH of the UR3 (Universal Robots' published values), metres and radians.
UR3_A = (0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0)
UR3_D = (0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819)
UR3_ALPHA = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
# UR3 joint ranges are +-360 deg on every joint.
UR3_LIMITS = ((-2 * np.pi, 2 * np.pi),) * 6
# A tool-down, elbow-up configuration (TCP at about (0.299, 0.112, 0.314) m) from which the start pose is reached.
UR3_HOME = (np.pi, -np.pi / 2, np.pi / 2, -np.pi / 2, -np.pi / 2, 0.0)


@dataclass(frozen=True)
class DHChain:
    """A serial arm in standard DH form: joint i is Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""

    a: tuple[float, ...] = UR3_A
    d: tuple[float, ...] = UR3_D
    alpha: tuple[float, ...] = UR3_ALPHA
    limits: tuple[tuple[float, float], ...] = field(default=UR3_LIMITS)

    @property
    def dof(self) -> int:
        return len(self.a)

    def frames(self, q: np.ndarray) -> list[np.ndarray]:
        """Homogeneous transforms of frames 0..n in the base frame (frame 0 = identity)."""
        out = [np.eye(4)]
        for qi, a, d, al in zip(q, self.a, self.d, self.alpha):
            ct, st, ca, sa = math.cos(qi), math.sin(qi), math.cos(al), math.sin(al)
            step = np.array(
                [
                    [ct, -st * ca, st * sa, a * ct],
                    [st, ct * ca, -ct * sa, a * st],
                    [0.0, sa, ca, d],
                    [0, 0, 0, 1.0],
                ]
            )
            out.append(out[-1] @ step)
        return out

    def fk(self, q: np.ndarray) -> np.ndarray:
        """TCP (flange) pose as a 4x4 transform."""
        return self.frames(q)[-1]

    def jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Geometric Jacobian (6 x n: linear rows, then angular) and the TCP pose."""
        frames = np.stack(self.frames(q))
        z, o = frames[:-1, :3, 2], frames[:-1, :3, 3]
        linear = np.cross(z, frames[-1, :3, 3] - o)
        return np.concatenate([linear.T, z.T]), frames[-1]

    def within_limits(self, q: np.ndarray) -> bool:
        lo, hi = np.array(self.limits).T
        return bool(np.all(q >= lo) and np.all(q <= hi))


def pose_error(current: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """6-vector (position error, small-angle orientation error) from ``current`` to ``goal``."""
    rc, rg = current[:3, :3], goal[:3, :3]
    rot = 0.5 * np.cross(rc.T, rg.T).sum(axis=0)
    return np.concatenate([goal[:3, 3] - current[:3, 3], rot])


@dataclass(frozen=True)
class IKResult:
    q: np.ndarray
    ok: bool
    position_error: float
    iterations: int


def solve_ik(
    chain: DHChain,
    goal: np.ndarray,
    q0: np.ndarray,
    *,
    tol: float = 1e-6,
    rot_tol: float = 1e-5,
    max_iter: int = 100,
    damping: float = 1e-3,
    max_joint_step: float = 0.5,
) -> IKResult:
    """Damped least squares on the full pose, from ``q0``.

    ``ok`` is False when it does not converge, leaves the joint limits, or needs a joint to swing more than
    ``max_joint_step`` rad from ``q0`` (a branch flip near a singularity, not a small Cartesian move).
    """
    q = np.array(q0, dtype=float)
    lam2 = damping**2
    iterations = 0
    while iterations < max_iter:
        jac, pose = chain.jacobian(q)
        err = pose_error(pose, goal)
        if np.linalg.norm(err[:3]) < tol and np.linalg.norm(err[3:]) < rot_tol:
            break
        q = q + jac.T @ np.linalg.solve(jac @ jac.T + lam2 * np.eye(6), err)
        iterations += 1
    err = pose_error(chain.fk(q), goal)
    pos_err, rot_err = float(np.linalg.norm(err[:3])), float(np.linalg.norm(err[3:]))
    ok = (
        pos_err < 10 * tol
        and rot_err < 10 * rot_tol
        and chain.within_limits(q)
        and float(np.max(np.abs(q - q0))) <= max_joint_step
    )
    return IKResult(q=q, ok=ok, position_error=pos_err, iterations=iterations)


def pose_at(orientation: np.ndarray, position: np.ndarray) -> np.ndarray:
    """4x4 transform from a 3x3 rotation and a position."""
    goal = np.eye(4)
    goal[:3, :3] = orientation
    goal[:3, 3] = position
    return goal


def walk_to(chain: DHChain, q0: np.ndarray, position: np.ndarray, step: float = 0.005) -> IKResult:
    """IK for ``position`` at the orientation of ``fk(q0)``, along a straight line in small steps.

    Short steps keep the damped least-squares solver on the branch of ``q0``; the result is not ok if any
    intermediate point fails.
    """
    start = chain.fk(np.asarray(q0, dtype=float))
    p0, p1 = start[:3, 3], np.asarray(position, dtype=float)
    n = max(1, int(np.ceil(np.linalg.norm(p1 - p0) / step)))
    q = np.asarray(q0, dtype=float)
    result = IKResult(q=q, ok=True, position_error=0.0, iterations=0)
    for k in range(1, n + 1):
        result = solve_ik(chain, pose_at(start[:3, :3], p0 + (p1 - p0) * k / n), q)
        if not result.ok:
            return result
        q = result.q
    return result
