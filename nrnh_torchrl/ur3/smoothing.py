"""B-spline smoothing of a TCP path and its execution time under TCP speed and acceleration limits (paper §3.4, 4.4).

The smoothed path is a clamped B-spline whose control points are the path's points (as geomdl's ``BSpline.Curve``
with a generated knot vector does), so it starts and ends exactly at the path's ends and stays in their convex hull
(inside A_search). Both paths are executed through the UR3 IK and timed with one rule: the TCP speed never exceeds
``v_max``, its tangential acceleration never exceeds ``a_max`` (trapezoidal profiles), and its normal acceleration
v²κ never exceeds ``a_max`` either — so the raw path, whose corners have infinite curvature, stops at every corner,
while the spline only slows down where it bends. Start and end are at rest.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.interpolate import BSpline

from envs.ur3.kinematics import UR3_HOME, DHChain, pose_at, solve_ik, walk_to

V_MAX = 0.10  # m/s, TCP speed limit (this project's choice; the paper states none)
A_MAX = 0.50  # m/s², TCP acceleration limit, tangential and normal
DEGREE, SAMPLES, CONTROL_POINTS = 3, 200, 10  # spline defaults (the paper names geomdl but no settings)


def dedupe(points: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """Drop consecutive repeats (a refused move leaves the TCP where it was)."""
    pts = np.asarray(points, dtype=float)
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(pts, axis=0), axis=1) > tol
    return pts[keep]


def clamped_bspline(control: np.ndarray, degree: int) -> BSpline:
    """Clamped uniform B-spline of ``degree`` on [0, 1] with the given control points (degree capped at n − 1)."""
    n = len(control)
    k = max(1, min(int(degree), n - 1))
    interior = np.linspace(0.0, 1.0, n - k + 1)[1:-1]
    knots = np.concatenate([np.zeros(k + 1), interior, np.ones(k + 1)])
    return BSpline(knots, control, k)


@dataclass(frozen=True)
class SmoothedPath:
    points: np.ndarray  # samples along the spline, first and last equal to the path's ends
    curvature: np.ndarray  # 1/m at each sample, from the spline's derivatives


def smooth_path(points: np.ndarray, degree: int = DEGREE, samples: int = SAMPLES,
                control_points: int | None = CONTROL_POINTS) -> SmoothedPath:
    """B-spline through the path's ends with (up to ``control_points`` evenly chosen of) its points as control.

    ``control_points=None`` uses every point: a cubic then follows each 5 mm zig-zag closely and still bends
    sharply; a few evenly spaced control points give the smooth sweep the paper's Fig. 8 shows.
    """
    if int(degree) < 2 or int(samples) < 2:
        raise ValueError(f"degree={degree!r}, samples={samples!r} are invalid; allowed: degree >= 2 (degree 1 is the "
                         "raw polyline), samples >= 2")
    control = dedupe(points)
    if len(control) < 2:
        return SmoothedPath(np.repeat(control[:1], 2, axis=0), np.zeros(2))
    if control_points is not None:
        if int(control_points) < 2:
            raise ValueError(f"control_points={control_points!r} is invalid; allowed: null or an integer >= 2")
        idx = np.unique(np.rint(np.linspace(0, len(control) - 1, min(len(control), int(control_points)))).astype(int))
        control = control[idx]
    spline = clamped_bspline(control, degree)
    u = np.linspace(0.0, 1.0, int(samples))
    pts = spline(u)
    pts[0], pts[-1] = control[0], control[-1]
    if spline.k < 2:  # two control points: a straight line
        return SmoothedPath(pts, np.zeros(len(u)))
    d1, d2 = spline.derivative(1)(u), spline.derivative(2)(u)
    speed = np.linalg.norm(d1, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = np.linalg.norm(np.cross(d1, d2), axis=1) / speed**3
    return SmoothedPath(pts, np.nan_to_num(kappa, nan=np.inf, posinf=np.inf))


def turning_curvature(points: np.ndarray) -> np.ndarray:
    """Discrete curvature at interior vertices: turning angle / mean length of the two adjacent segments."""
    pts = dedupe(points)
    if len(pts) < 3:
        return np.zeros(0)
    seg = np.diff(pts, axis=0)
    length = np.linalg.norm(seg, axis=1)
    cos = np.einsum("ij,ij->i", seg[:-1], seg[1:]) / (length[:-1] * length[1:])
    return np.arccos(np.clip(cos, -1.0, 1.0)) / (0.5 * (length[:-1] + length[1:]))


def corner_caps(points: np.ndarray, v_max: float, angle_tol: float = 1e-6) -> np.ndarray:
    """Speed caps at the vertices of a polyline: 0 at the ends and wherever the direction changes, v_max elsewhere."""
    caps = np.full(len(points), float(v_max))
    caps[[0, -1]] = 0.0
    seg = np.diff(points, axis=0)
    unit = seg / np.linalg.norm(seg, axis=1, keepdims=True)
    turned = np.einsum("ij,ij->i", unit[:-1], unit[1:]) < np.cos(angle_tol)
    caps[1:-1][turned] = 0.0
    return caps


def curvature_caps(curvature: np.ndarray, v_max: float, a_max: float) -> np.ndarray:
    """Speed caps v ≤ sqrt(a_max / κ) from the normal-acceleration limit, 0 at the ends."""
    with np.errstate(divide="ignore"):
        caps = np.minimum(float(v_max), np.sqrt(float(a_max) / np.asarray(curvature, dtype=float)))
    caps[[0, -1]] = 0.0
    return caps


def _segment_time(length: float, v0: float, v1: float, v_max: float, a: float) -> float:
    """Fastest traverse of a straight piece from v0 to v1: accelerate, cruise at ≤ v_max, decelerate."""
    if length <= 0.0:
        return 0.0
    peak = min(v_max, np.sqrt(a * length + 0.5 * (v0 * v0 + v1 * v1)))
    accel, decel = (peak - v0) / a, (peak - v1) / a
    cruise = (length - (2 * peak * peak - v0 * v0 - v1 * v1) / (2 * a)) / peak
    return accel + decel + max(0.0, cruise)


def traverse_time(points: np.ndarray, caps: np.ndarray, v_max: float = V_MAX, a_max: float = A_MAX) -> float:
    """Time-optimal traverse of a sampled path with vertex speed caps (forward and backward acceleration passes)."""
    pts = np.asarray(points, dtype=float)
    if len(pts) < 2:
        return 0.0
    length = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    v = np.asarray(caps, dtype=float).copy()
    for i in range(1, len(v)):
        v[i] = min(v[i], np.sqrt(v[i - 1] ** 2 + 2 * a_max * length[i - 1]))
    for i in range(len(v) - 2, -1, -1):
        v[i] = min(v[i], np.sqrt(v[i + 1] ** 2 + 2 * a_max * length[i]))
    return float(sum(_segment_time(length[i], v[i], v[i + 1], v_max, a_max) for i in range(len(length))))


def track_ik(points: np.ndarray, chain: DHChain | None = None) -> tuple[np.ndarray, float]:
    """Joint angles for each TCP point (tool pointing down), warm-started along the path; and the largest TCP
    error. Raises ValueError if a point cannot be reached."""
    chain = chain or DHChain()
    pts = np.asarray(points, dtype=float)
    first = walk_to(chain, np.array(UR3_HOME), pts[0])
    if not first.ok:
        raise ValueError(f"path start {pts[0].tolist()} is not reachable")
    orientation = chain.fk(first.q)[:3, :3]
    q, joints, worst = first.q, [first.q], first.position_error
    for i, point in enumerate(pts[1:], start=1):
        res = solve_ik(chain, pose_at(orientation, point), q)
        if not res.ok:
            raise ValueError(f"path point {i} {point.tolist()} is not reachable from the previous one")
        q = res.q
        joints.append(q)
        worst = max(worst, res.position_error)
    return np.array(joints), float(worst)


@dataclass(frozen=True)
class PathReport:
    """Table 3's timing columns for one path, with what they rest on."""

    points: int
    length_raw_m: float
    length_bspline_m: float
    time_default_s: float
    time_bspline_s: float
    peak_curvature_raw: float
    peak_curvature_bspline: float
    max_deviation_m: float  # largest distance from a spline sample to the nearest raw point
    ik_error_max_m: float

    def as_dict(self) -> dict:
        return asdict(self)


def path_report(path: np.ndarray, degree: int = DEGREE, samples: int = SAMPLES,
                control_points: int | None = CONTROL_POINTS,
                v_max: float = V_MAX, a_max: float = A_MAX) -> tuple[PathReport, SmoothedPath]:
    """Smooth ``path``, execute both versions through IK, and time them under the same limits."""
    raw = dedupe(path)
    smooth = smooth_path(raw, degree, samples, control_points)
    _, err_raw = track_ik(raw)
    _, err_smooth = track_ik(smooth.points)
    raw_curv = turning_curvature(raw)
    report = PathReport(
        points=len(path),
        length_raw_m=float(np.linalg.norm(np.diff(raw, axis=0), axis=1).sum()),
        length_bspline_m=float(np.linalg.norm(np.diff(smooth.points, axis=0), axis=1).sum()),
        time_default_s=traverse_time(raw, corner_caps(raw, v_max), v_max, a_max) if len(raw) > 1 else 0.0,
        time_bspline_s=traverse_time(smooth.points, curvature_caps(smooth.curvature, v_max, a_max), v_max, a_max),
        peak_curvature_raw=float(raw_curv.max()) if raw_curv.size else 0.0,
        peak_curvature_bspline=float(np.max(turning_curvature(smooth.points), initial=0.0)),
        max_deviation_m=float(np.linalg.norm(smooth.points[:, None] - raw[None], axis=2).min(axis=1).max()),
        ik_error_max_m=max(err_raw, err_smooth),
    )
    return report, smooth
