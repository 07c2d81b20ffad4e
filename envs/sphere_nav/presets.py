"""SphereNav parameters: defaults and checks, the thesis Table 5 stages, named scenes, and reward variants.

Precedence when an env is built: defaults < ``preset`` < ``stage`` row < explicit keyword arguments.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from numbers import Integral, Real
from typing import Any

from envs.perturb.config import SPHERENAV_OPTIONS, Perturbations, parse_perturbations
from envs.sim.arguments import UnknownArgument

# ``frame``: the axes the observation and the action are expressed in (see SphereNavConfig).
FRAMES = ("world", "goal")
# ``goal_metric``: the goal distance and direction the reward sees (see SphereNavConfig)
GOAL_METRICS = ("euclidean", "path", "safe_path")
OBSERVATION_FEATURES = ("lidar", "lidar_rate", "goal_rel", "goal_dir", "goal_dist", "velocity", "position")
CURRICULUM_OBSERVATION = ("lidar", "goal_rel", "velocity", "goal_dir", "goal_dist")
# §3.2.2–3.3.2 order: 24 lidar + goal_rel + position + velocity + goal_dist = 31 dims.
POSITION_OBSERVATION = ("lidar", "goal_rel", "position", "velocity", "goal_dist")


def _fail(name: str, value: Any, allowed: str) -> ValueError:
    return ValueError(f"{name}={value!r} is invalid; allowed: {allowed}")


def _real(
    name: str, value: Any, low: float | None = None, *, strict: bool = False, optional: bool = False
) -> Any:
    if value is None and optional:
        return None
    bound = "" if low is None else (f" > {low}" if strict else f" >= {low}")
    if isinstance(value, bool) or not isinstance(value, Real) or not math.isfinite(value):
        raise _fail(name, value, f"a finite number{bound}" + (" or null" if optional else ""))
    if low is not None and (value <= low if strict else value < low):
        raise _fail(name, value, f"a number{bound}")
    return float(value)


def _int(name: str, value: Any, low: int, *, optional: bool = False) -> Any:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, Integral) or value < low:
        raise _fail(name, value, f"an integer >= {low}" + (" or null" if optional else ""))
    return int(value)


def _bool(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise _fail(name, value, "true or false")
    return value


def _pair(name: str, value: Any, low: float, *, ordered: bool, optional: bool = False) -> Any:
    if value is None and optional:
        return None
    what = "[low, high] with " if ordered else "[x, y] with "
    allowed = (
        what
        + f"finite numbers >= {low}"
        + (", low <= high" if ordered else "")
        + (" or null" if optional else "")
    )
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != 2:
        raise _fail(name, value, allowed)
    try:
        pair = (_real(name, value[0], low), _real(name, value[1], low))
    except ValueError:
        raise _fail(name, list(value), allowed) from None
    if ordered and pair[0] > pair[1]:
        raise _fail(name, list(value), allowed)
    return pair


@dataclass(frozen=True)
class SphereNavConfig:
    """Every SphereNav setting; the defaults are the thesis curriculum environment (stage 1).

    ``dynamic_speed_scale`` scales the obstacles' angular frequency (ω ~ U[omega_range]·scale rad/s); it is
    not a speed in m/s. ``None`` means "derived": goal → (0.8A, 0.8A), start → random, start_high →
    clip(0.15A, 1.5, 6), spawn_height → robot_radius (resting on the floor), lidar_range → max(10, 0.35A),
    reward → the preset's intended reward variant (the curriculum one without a preset). ``observation``
    concatenates features in the order given, from :data:`OBSERVATION_FEATURES`; ``lidar_rate`` (not in the
    thesis) is each ray's range change per second, clipped (``envs.sphere_nav.env.LIDAR_RATE_CLIP``).

    ``frame="world"`` (the thesis) gives lidar ray k at 2πk/n from world +x and every vector feature and the
    action in world axes. ``frame="goal"`` (not in the thesis) turns all of them about the vertical so that +x
    points at the goal: ray 0 points at the goal, ``velocity`` is (along, across) the goal direction,
    ``goal_rel`` is (d, 0), ``goal_dir`` is (1, 0), ``position`` stays in world axes, and the action (along,
    across) is turned back to world axes and clipped to [-1, 1] per axis. A scene seen from any bearing then
    looks the same to the policy, so it need not learn each bearing separately.

    ``goal_metric="euclidean"`` (the thesis) gives the reward the straight-line goal distance and direction.
    ``"path"`` (not in the thesis) gives it the length and first direction of the shortest path round the
    static boxes (``envs.sim.path_distance``); ``"safe_path"`` (not in the thesis) the cost and steepest-descent
    direction of the cheapest way to the goal when a metre within ``path_margin`` of a box or wall costs up to
    ``1 + path_cost`` (``envs.sim.safe_path_field``). With either, the observation, success and
    ``info["goal_distance"]`` stay straight-line.

    ``perturb`` (not in the thesis) makes the robot imperfect: lidar noise and faults, actuation delay, lag and
    noise, and per-episode dynamics randomisation (:class:`envs.perturb.config.Perturbations`; all off by default).
    """

    arena_size: float = 10.0
    n_static: int = 2
    n_dynamic: int = 1
    dynamic_speed_scale: float = 0.45
    omega_range: tuple[float, float] = (0.25, 0.80)
    orbital_fraction: float = 0.0
    goal: tuple[float, float] | None = None
    start: tuple[float, float] | None = None
    start_low: float = 0.6
    start_high: float | None = None
    start_goal_min_dist: float = 3.0
    static_clearance: float = 2.0
    dynamic_clearance: float = 2.2
    box_half_extent_range: tuple[float, float] = (0.45, 1.10)
    cylinder_radius_range: tuple[float, float] = (0.35, 0.55)
    layout_seed: int | None = None
    max_steps: int = 1800
    success_radius: float = 0.55
    robot_radius: float = 0.25
    robot_mass: float = 1.0
    linear_damping: float = 0.05
    angular_damping: float = 0.05
    lateral_friction: float = 0.8
    force_scale: float = 4.0
    substeps: int = 6
    spawn_height: float | None = None
    lidar_rays: int = 24
    lidar_range: float | None = None
    frame: str = "world"
    goal_metric: str = "euclidean"
    path_margin: float = 0.9
    path_cost: float = 4.0
    observation: tuple[str, ...] = CURRICULUM_OBSERVATION
    reward: Mapping[str, Any] | str | None = None
    legacy_ground_contact_collision: bool = False
    legacy_lidar_fraction: bool = False
    force_shield: bool = False
    perturb: Perturbations | Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        a = _real("arena_size", self.arena_size, 0.0, strict=True)
        set_(self, "arena_size", a)
        for name in ("n_static", "n_dynamic"):
            set_(self, name, _int(name, getattr(self, name), 0))
        for name in ("max_steps", "substeps", "lidar_rays"):
            set_(self, name, _int(name, getattr(self, name), 1))
        set_(self, "layout_seed", _int("layout_seed", self.layout_seed, 0, optional=True))
        for name in (
            "dynamic_speed_scale",
            "start_goal_min_dist",
            "static_clearance",
            "dynamic_clearance",
            "force_scale",
            "lateral_friction",
            "start_low",
            "path_margin",
            "path_cost",
        ):
            set_(self, name, _real(name, getattr(self, name), 0.0))
        for name in ("success_radius", "robot_radius", "robot_mass"):
            set_(self, name, _real(name, getattr(self, name), 0.0, strict=True))
        for name in ("linear_damping", "angular_damping", "orbital_fraction"):
            value = _real(name, getattr(self, name), 0.0)
            if value > 1.0:
                raise _fail(name, value, "a number in [0, 1]")
            set_(self, name, value)
        set_(self, "omega_range", _pair("omega_range", self.omega_range, 0.0, ordered=True))
        for name in ("box_half_extent_range", "cylinder_radius_range"):
            pair = _pair(name, getattr(self, name), 0.0, ordered=True)
            if pair[0] <= 0.0:
                raise _fail(name, list(pair), "[low, high] with 0 < low <= high")
            set_(self, name, pair)
        for name in ("goal", "start"):
            xy = _pair(name, getattr(self, name), 0.0, ordered=False, optional=True)
            if xy is not None and max(xy) > a:
                raise _fail(name, list(xy), f"a point inside the arena [0, {a}]²")
            set_(self, name, xy)
        high = _real("start_high", self.start_high, 0.0, optional=True)
        set_(self, "start_high", high)
        if not self.start_low < self.start_high_m <= a:
            raise ValueError(
                f"start_low={self.start_low!r}, start_high={self.start_high_m!r} are invalid; "
                f"allowed: 0 <= start_low < start_high <= arena_size={a}"
            )
        spawn = _real("spawn_height", self.spawn_height, 0.0, optional=True)
        if spawn is not None and spawn < self.robot_radius:
            raise _fail("spawn_height", spawn, f"null or a height >= robot_radius={self.robot_radius}")
        set_(self, "spawn_height", spawn)
        lidar_range = _real("lidar_range", self.lidar_range, 0.0, optional=True)
        if lidar_range is not None and lidar_range <= self.robot_radius:
            raise _fail("lidar_range", lidar_range, f"null or a range > robot_radius={self.robot_radius}")
        set_(self, "lidar_range", lidar_range)
        set_(self, "observation", _features(self.observation))
        if self.frame not in FRAMES:
            raise _fail("frame", self.frame, f"one of {', '.join(FRAMES)}")
        if self.goal_metric not in GOAL_METRICS:
            raise _fail("goal_metric", self.goal_metric, f"one of {', '.join(GOAL_METRICS)}")
        if self.reward is not None and not isinstance(self.reward, str | Mapping):
            raise _fail(
                "reward", self.reward, "null, a reward variant name, or a mapping term -> {weight, ...}"
            )
        for name in ("legacy_ground_contact_collision", "legacy_lidar_fraction", "force_shield"):
            _bool(name, getattr(self, name))
        set_(self, "perturb", parse_perturbations(self.perturb, "SphereNav", SPHERENAV_OPTIONS))

    # Derived values ("None means derived").
    @property
    def goal_xy(self) -> tuple[float, float]:
        return self.goal if self.goal is not None else (0.8 * self.arena_size, 0.8 * self.arena_size)

    @property
    def start_high_m(self) -> float:
        if self.start_high is not None:
            return self.start_high
        return min(max(0.15 * self.arena_size, 1.5), 6.0)

    @property
    def spawn_z(self) -> float:
        return self.spawn_height if self.spawn_height is not None else self.robot_radius

    @property
    def lidar_range_m(self) -> float:
        return self.lidar_range if self.lidar_range is not None else max(10.0, 0.35 * self.arena_size)

    @property
    def n_orbital(self) -> int:
        return round(self.orbital_fraction * self.n_dynamic)

    @property
    def omega_bounds(self) -> tuple[float, float]:
        lo, hi = self.omega_range
        return lo * self.dynamic_speed_scale, hi * self.dynamic_speed_scale


def _features(value: Any) -> tuple[str, ...]:
    allowed = ", ".join(OBSERVATION_FEATURES)
    if isinstance(value, str) or not isinstance(value, Sequence) or not value:
        raise _fail("observation", value, f"a non-empty list of features from {allowed}")
    for feature in value:
        if feature not in OBSERVATION_FEATURES:
            raise ValueError(f"unknown observation feature {feature!r}; allowed: {allowed}")
    if len(set(value)) != len(value):
        raise _fail("observation", list(value), "each feature at most once")
    return tuple(value)


CONFIG_FIELDS = tuple(f.name for f in fields(SphereNavConfig))

# Thesis Table 5: arena side (m), static boxes, dynamic cylinders, angular-frequency scale, orbital fraction.
STAGES: dict[int, dict[str, Any]] = {
    stage: dict(arena_size=a, n_static=s, n_dynamic=d, dynamic_speed_scale=v, orbital_fraction=o)
    for stage, (a, s, d, v, o) in {
        1: (10.0, 2, 1, 0.45, 0.0),
        2: (20.0, 2, 2, 0.65, 0.0),
        3: (30.0, 2, 3, 0.85, 0.0),
        4: (40.0, 3, 3, 1.00, 0.0),
        5: (50.0, 3, 4, 1.20, 0.0),
        6: (50.0, 4, 5, 1.40, 0.5),
    }.items()
}

_LEGACY_OFF = dict(legacy_ground_contact_collision=False, legacy_lidar_fraction=False, force_shield=False)
_CURRICULUM = dict(goal=None, max_steps=1800, success_radius=0.55, observation=CURRICULUM_OBSERVATION)

# Our inference, not a thesis number: dropped from 0.4625 m with 1 substep (1/240 s) per env step, the sphere
# first touches the plane on env step 50 (measured; heights 0.4575–0.465 m all give 50). With
# legacy_ground_contact_collision=True that contact ends every episode at step 50 with return
# 50·(−0.1·4.24) − 100 ≈ −121.2, the thesis's Table 9.
BASELINE_SPAWN_HEIGHT = 0.4625

PRESETS: dict[str, dict[str, Any]] = {
    # §3.1: obstacle-free 5 m arena, fixed start and goal, 28-dim observation.
    "baseline": dict(
        arena_size=5.0,
        n_static=0,
        n_dynamic=0,
        start=(1.0, 1.0),
        goal=(4.0, 4.0),
        success_radius=0.3,
        max_steps=500,
        observation=("lidar", "position", "velocity"),
        substeps=1,
        spawn_height=BASELINE_SPAWN_HEIGHT,
        **_LEGACY_OFF,
    ),
    # §3.2.2: the thesis's 4.8 m "inset" arena is modelled as the 5 m arena with a 0.45 m success radius.
    "refined": dict(
        arena_size=5.0,
        n_static=0,
        n_dynamic=0,
        goal=(4.0, 4.0),
        start_low=0.8,
        start_high=1.8,
        success_radius=0.45,
        max_steps=1000,
        observation=POSITION_OBSERVATION,
        **_LEGACY_OFF,
    ),
    # §3.2.3: obstacle-free 6 m arena for TD3 / SAC.
    "final": dict(
        arena_size=6.0,
        n_static=0,
        n_dynamic=0,
        goal=(4.8, 4.8),
        start_low=0.6,
        start_high=1.5,
        success_radius=0.45,
        max_steps=1000,
        observation=POSITION_OBSERVATION,
        **_LEGACY_OFF,
    ),
    # §3.3.2: two fixed static boxes in a 10 m arena. The thesis gives no coordinates; layout seed 6 (our
    # choice) puts one box on the start-goal diagonal at (3.9, 3.9) and one beside it at (6.4, 3.6).
    "controlled_static": dict(
        arena_size=10.0,
        n_static=2,
        n_dynamic=0,
        layout_seed=6,
        goal=(7.8, 7.8),
        success_radius=0.55,
        max_steps=1800,
        observation=CURRICULUM_OBSERVATION,
        **_LEGACY_OFF,
    ),
    # §3.3.2: the same arena with two moving cylinders instead, ω ∈ [0.35, 0.95] rad/s. Layout seed 5 (our
    # choice) centres both near the diagonal, at (5.1, 3.2) and (4.0, 4.2).
    "controlled_dynamic": dict(
        arena_size=10.0,
        n_static=0,
        n_dynamic=2,
        layout_seed=5,
        goal=(7.8, 7.8),
        success_radius=0.55,
        max_steps=1800,
        omega_range=(0.35, 0.95),
        dynamic_speed_scale=1.0,
        orbital_fraction=0.0,
        observation=CURRICULUM_OBSERVATION,
        **_LEGACY_OFF,
    ),
    # §3.4.2, Table 5.
    **{f"stage{k}": {**row, **_CURRICULUM, **_LEGACY_OFF} for k, row in STAGES.items()},
}

# The reward variant (conf/reward/spherenav_<variant>.yaml) each scene was designed with.
INTENDED_REWARD: dict[str, str] = {
    "baseline": "baseline",
    "refined": "refined",
    "final": "final",
    "controlled_static": "controlled",
    "controlled_dynamic": "controlled",
    **{f"stage{k}": "curriculum" for k in STAGES},
}

_CONTROLLED_TERMS = {
    "progress": {"weight": 12.0},
    "time": {"weight": 0.015},
    "control": {"weight": 0.01, "norm": "squared"},
    "safety": {"weight": 8.0, "margin": 0.9, "power": 2.0, "normalize": True},
    "alignment": {"weight": 0.2, "clip": None},
}

REWARDS: dict[str, dict[str, dict[str, Any]]] = {
    # §3.1.2
    "baseline": {
        "distance": {"weight": 0.1},
        "terminal": {"weight": 1.0, "success": 100.0, "collision": -100.0, "timeout": 0.0},
    },
    # §3.2.2
    "refined": {
        "progress": {"weight": 20.0, "clip": [0.0, 0.5]},
        "goal_shaping": {"weight": 1.0, "kind": "inverse"},
        "alignment": {"weight": 3.0, "clip": [-0.5, 1.0]},
        "control": {"weight": 0.0005, "norm": "l2"},
        "safety": {"weight": 5.0, "margin": 0.6, "power": 1.0, "normalize": False},
        "terminal": {"weight": 1.0, "success": 100.0, "collision": -15.0, "timeout": -5.0},
    },
    # §3.2.3
    "final": {
        "progress": {"weight": 8.0},
        "time": {"weight": 0.02},
        "control": {"weight": 0.01, "norm": "squared"},
        "safety": {"weight": 4.0, "margin": 0.55, "power": 2.0, "normalize": True},
        "goal_shaping": {"weight": 0.3, "kind": "tanh"},
        "terminal": {"weight": 1.0, "success": 150.0, "collision": -120.0, "timeout": 0.0},
    },
    # §3.3.2 (static and dynamic controlled scenes)
    "controlled": {
        **_CONTROLLED_TERMS,
        "slow": {"weight": 0.04, "margin": 1.1, "normalize": False},
        "stall": {"weight": 0.01, "threshold": 0.004},
        "terminal": {"weight": 1.0, "success": 200.0, "collision": -180.0, "timeout": 0.0},
    },
    # §3.4.3
    "curriculum": {
        **_CONTROLLED_TERMS,
        "slow": {"weight": 0.04, "margin": 1.1, "normalize": True},
        "goal_shaping": {"weight": 0.25, "kind": "tanh"},
        "stall": {"weight": 0.01, "threshold": 0.004},
        "terminal": {"weight": 1.0, "success": 220.0, "collision": -180.0, "timeout": 0.0},
    },
}


def reward_terms(reward: Mapping[str, Any] | str | None, preset: str | None = None) -> Mapping[str, Any]:
    """The term mapping for ``reward``: a mapping as is, a variant name (``final`` or ``spherenav_final``), or
    None for the preset's intended variant (the curriculum one without a preset)."""
    if isinstance(reward, Mapping):
        return reward
    name = (
        INTENDED_REWARD.get(preset or "", "curriculum")
        if reward is None
        else reward.removeprefix("spherenav_")
    )
    if name not in REWARDS:
        raise _fail("reward", reward, f"a mapping or one of {', '.join(REWARDS)}")
    return REWARDS[name]


def resolve_config(
    preset: str | None = None, stage: int | None = None, overrides: Mapping[str, Any] | None = None
) -> SphereNavConfig:
    """Merge defaults < preset < Table 5 stage row < overrides and validate the result."""
    kwargs: dict[str, Any] = {}
    if preset is not None:
        if preset not in PRESETS:
            raise _fail("preset", preset, ", ".join(PRESETS))
        kwargs.update(PRESETS[preset])
    if stage is not None:
        if isinstance(stage, bool) or stage not in STAGES:
            raise _fail("stage", stage, ", ".join(map(str, STAGES)))
        kwargs.update(STAGES[stage])
    overrides = dict(overrides or {})
    unknown = sorted(set(overrides) - set(CONFIG_FIELDS))
    if unknown:
        raise UnknownArgument(
            f"unknown SphereNav argument(s) {unknown}; allowed: preset, stage, render_mode, "
            f"{', '.join(CONFIG_FIELDS)}", unknown
        )
    kwargs.update(overrides)
    return SphereNavConfig(**kwargs)
