"""Every CarSearch setting, its default and its check (ValueError naming the value and what is allowed).

Speeds (Appendix A is inconsistent: 9.4 m/s from the motor's no-load rpm, "194 rad" for the steering) are chosen
for a 0.24 m indoor car instead: u1 = 0.25 m/s, full lock 30° on a 0.16 m wheelbase (R_min ≈ 0.28 m), so
``forward`` moves 25 cm, ``back`` 12.5 cm and a three-point turn turns ≈ 90° (see :mod:`envs.car.actions`).
Servo angles are measured from the car's right side, counter-clockwise: 90° looks straight ahead, 15° right,
165° left (paper; the published code used 40°/85°/135°). Views and collision bits are ordered [left, front, right].
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from envs.car.actions import ACTION_NAMES, MacroTiming
from envs.car.scene import Operator
from envs.perturb.config import CAR_OPTIONS, Perturbations, parse_perturbations
from envs.sim.arguments import UnknownArgument
from envs.sim.car_kinematics import CarGeometry

ACTION_MODES = ("discrete", "continuous")
CAMERA_TRIGGERS = ("blocked", "always", "never")
SUCCESS_SOURCES = ("ground_truth", "external")
# Observation-vector features and their widths.
FEATURES = {"ultrasonic": 1, "blocked": 1, "collision_case": 5, "collision_bits": 3, "target_in_view": 3,
            "pose": 4, "last_action": 4}


def _bad(name: str, value: Any, allowed: str) -> ValueError:
    return ValueError(f"{name}={value!r} is invalid; allowed: {allowed}")


def _number(name: str, value: Any, low: float = -math.inf, high: float = math.inf, *, integer: bool = False,
            open_low: bool = False) -> Any:
    kind = "an integer" if integer else "a finite number"
    bounds = f" in {'(' if open_low else '['}{low}, {high}]"
    ok_type = isinstance(value, int) if integer else isinstance(value, int | float)
    if isinstance(value, bool) or not ok_type or not math.isfinite(value):
        raise _bad(name, value, kind + bounds)
    if not (low < value <= high if open_low else low <= value <= high):
        raise _bad(name, value, kind + bounds)
    return int(value) if integer else float(value)


def _choice(name: str, value: Any, allowed: Sequence[str]) -> str:
    if value not in allowed:
        raise _bad(name, value, ", ".join(allowed))
    return value


def _names(name: str, value: Any, allowed: Sequence[str], *, unique: bool = True) -> tuple[str, ...]:
    if isinstance(value, str) or not isinstance(value, Sequence) or not value:
        raise _bad(name, value, f"a non-empty list of {', '.join(allowed)}")
    for item in value:
        if item not in allowed:
            raise ValueError(f"{name}: {item!r} is not known; allowed: {', '.join(allowed)}")
    if unique and len(set(value)) != len(value):
        raise _bad(name, list(value), "a list without repeats")
    return tuple(value)


def _numbers(name: str, value: Any, n: int) -> tuple[float, ...]:
    if isinstance(value, str) or not isinstance(value, Sequence) or len(value) != n:
        raise _bad(name, value, f"a list of {n} numbers")
    return tuple(_number(f"{name}[{i}]", v) for i, v in enumerate(value))


@dataclass(frozen=True)
class CarSearchConfig:
    """Defaults reproduce the paper's setting with the physical choices above."""

    layout: str = "car_static_a"
    action_mode: str = "discrete"
    actions: tuple[str, ...] = ACTION_NAMES
    max_steps: int = 30
    # motion (defaults from MacroTiming and CarGeometry, so each number lives in one place)
    speed: float = MacroTiming.speed
    forward_s: float = MacroTiming.forward_s
    back_s: float = MacroTiming.back_s
    turn_segment_s: float = MacroTiming.turn_segment_s
    turn_repeats: int = MacroTiming.turn_repeats
    turn_steer: float = MacroTiming.turn_steer
    substep_s: float = 0.02
    halt_on_obstacle: bool = True
    car_size: tuple[float, float, float] = (CarGeometry.length, CarGeometry.width, CarGeometry.height)
    wheelbase: float = CarGeometry.wheelbase
    max_steer_deg: float = CarGeometry.max_steer_deg
    # sensors (mounted on the servo head, sensor_offset m ahead of the front bumper)
    sensor_offset: float = 0.02
    ultrasonic_height: float = 0.05
    ultrasonic_range: tuple[float, float] = (0.02, 4.0)
    ultrasonic_beam_deg: float = 15.0
    ultrasonic_rays: int = 5
    obstacle_threshold: float = 0.25
    side_threshold: float = 0.25
    servo_angles_deg: tuple[float, float, float] = (15.0, 90.0, 165.0)
    camera_trigger: str = "blocked"
    image_size: tuple[int, int] = (150, 150)
    camera_fov_deg: float = 60.0
    camera_height: float = 0.12
    camera_pitch_deg: float = -10.0
    # target
    target_size: float = 0.06
    target_min_pixels: int = 100
    success_source: str = "ground_truth"
    # dynamic arena (the scripted operator)
    operator: Mapping[str, Any] | None = None
    # observation and reward
    observation: tuple[str, ...] = ("ultrasonic", "collision_case")
    views_in_obs: bool = True
    reward: Mapping[str, Any] | None = None
    # imperfect sensors and actuation (envs.perturb.config.Perturbations; all off by default)
    perturb: Perturbations | Mapping[str, Any] | None = None
    timing: MacroTiming = field(init=False)
    geometry: CarGeometry = field(init=False)
    operator_rules: Operator | None = field(init=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not isinstance(self.layout, str) or not self.layout:
            raise _bad("layout", self.layout, "a bundled layout name or a path to a layout file")
        _choice("action_mode", self.action_mode, ACTION_MODES)
        set_(self, "actions", _names("actions", self.actions, ACTION_NAMES))
        _number("max_steps", self.max_steps, 1, integer=True)
        for name in ("speed", "forward_s", "back_s", "turn_segment_s", "substep_s", "wheelbase", "target_size",
                     "obstacle_threshold", "side_threshold", "camera_height", "ultrasonic_height"):
            _number(name, getattr(self, name), 0.0, open_low=True)
        _number("turn_repeats", self.turn_repeats, 0, integer=True)
        _number("turn_steer", self.turn_steer, -1.0, 1.0)
        _number("max_steer_deg", self.max_steer_deg, 0.0, 89.0, open_low=True)
        _number("sensor_offset", self.sensor_offset, 0.0)
        _number("ultrasonic_beam_deg", self.ultrasonic_beam_deg, 0.0, 90.0)
        _number("ultrasonic_rays", self.ultrasonic_rays, 1, integer=True)
        _number("camera_fov_deg", self.camera_fov_deg, 1.0, 150.0)
        _number("camera_pitch_deg", self.camera_pitch_deg, -89.0, 89.0)
        _number("target_min_pixels", self.target_min_pixels, 1, integer=True)
        size = _numbers("car_size", self.car_size, 3)
        if min(size) <= 0:
            raise _bad("car_size", list(self.car_size), "3 numbers > 0 (length, width, height)")
        set_(self, "car_size", size)
        lo, hi = _numbers("ultrasonic_range", self.ultrasonic_range, 2)
        if not 0.0 <= lo < hi:
            raise _bad("ultrasonic_range", list(self.ultrasonic_range), "[min, max] with 0 <= min < max")
        set_(self, "ultrasonic_range", (lo, hi))
        angles = _numbers("servo_angles_deg", self.servo_angles_deg, 3)
        if not 0.0 < angles[0] < angles[1] < angles[2] < 180.0:
            raise _bad("servo_angles_deg", list(self.servo_angles_deg),
                       "3 increasing angles in (0, 180): right, front, left (90 = straight ahead)")
        set_(self, "servo_angles_deg", angles)
        if isinstance(self.image_size, str) or not isinstance(self.image_size, Sequence) or len(self.image_size) != 2:
            raise _bad("image_size", self.image_size, "[height, width], integers >= 8")
        set_(self, "image_size", tuple(_number(f"image_size[{i}]", v, 8, 1024, integer=True)
                                       for i, v in enumerate(self.image_size)))
        _choice("camera_trigger", self.camera_trigger, CAMERA_TRIGGERS)
        _choice("success_source", self.success_source, SUCCESS_SOURCES)
        for name in ("halt_on_obstacle", "views_in_obs"):
            if not isinstance(getattr(self, name), bool):
                raise _bad(name, getattr(self, name), "true or false")
        set_(self, "observation", _names("observation", self.observation, tuple(FEATURES)))
        set_(self, "timing", MacroTiming(self.speed, self.forward_s, self.back_s, self.turn_segment_s,
                                         self.turn_repeats, self.turn_steer))
        set_(self, "geometry", CarGeometry(*size, self.wheelbase, self.max_steer_deg))
        set_(self, "operator_rules", _operator(self.operator))
        set_(self, "perturb", parse_perturbations(self.perturb, "CarSearch", CAR_OPTIONS))

    @property
    def observation_size(self) -> int:
        return sum(FEATURES[f] for f in self.observation)


def _operator(spec: Mapping[str, Any] | None) -> Operator | None:
    """``operator: {enabled, every_steps, blocks_per_move, max_shift, gap}``; None or enabled=false → static."""
    if spec is None:
        return None
    if not isinstance(spec, Mapping):
        raise _bad("operator", spec, "null or a mapping {enabled, every_steps, blocks_per_move, max_shift, gap}")
    allowed = ("enabled", "every_steps", "blocks_per_move", "max_shift", "gap")
    for key in spec:
        if key not in allowed:
            raise ValueError(f"operator.{key} is not known; allowed: {', '.join(allowed)}")
    if not spec.get("enabled", True):
        return None
    defaults = Operator()
    return Operator(
        every_steps=_number("operator.every_steps", spec.get("every_steps", defaults.every_steps), 1, integer=True),
        blocks_per_move=_number("operator.blocks_per_move", spec.get("blocks_per_move", defaults.blocks_per_move), 1,
                                integer=True),
        max_shift=_number("operator.max_shift", spec.get("max_shift", defaults.max_shift), 0.0, open_low=True),
        gap=_number("operator.gap", spec.get("gap", defaults.gap), 0.0),
    )


def resolve_config(kwargs: Mapping[str, Any]) -> CarSearchConfig:
    """Build the config from env kwargs, rejecting unknown names with the list of allowed ones."""
    known = [f.name for f in fields(CarSearchConfig) if f.init]
    for key in kwargs:
        if key not in known:
            raise UnknownArgument(f"CarSearch parameter {key!r} is not known; allowed: {', '.join(known)}", [key])
    return CarSearchConfig(**kwargs)
