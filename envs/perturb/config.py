"""The perturbation options, their units, their defaults (all off) and their checks."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

from envs.sim.arguments import UnknownArgument

SENSOR_LIDAR = ("lidar_noise_m", "lidar_noise_rel", "lidar_dropout", "lidar_quantum_m", "lidar_stuck")
SENSOR_SONAR = ("sonar_noise_m", "sonar_missed_echo")
SENSOR_IMAGE = ("image_noise", "image_brightness", "image_contrast", "image_blur_px")
ACTUATION = ("action_delay_steps", "action_lag_s", "action_noise", "actuation_scale")
DYNAMICS = ("mass_rel", "friction_rel", "restitution", "obstacle_speed_rel")
# The options each env reads; any other active option is refused (it would silently do nothing).
SPHERENAV_OPTIONS = (*SENSOR_LIDAR, *ACTUATION, *DYNAMICS)
CAR_OPTIONS = (*SENSOR_SONAR, *SENSOR_IMAGE, "action_delay_steps")


@dataclass(frozen=True)
class Perturbations:
    """One env's perturbations; each default is the unperturbed robot.

    Sensors (what the robot observes; rewards, collisions and success use the true state):
      lidar_noise_m: Gaussian range noise, σ in metres.
      lidar_noise_rel: Gaussian range noise proportional to the range (σ = lidar_noise_rel × range).
      lidar_dropout: probability, per ray and step, of a missed return (the ray reads its maximum range).
      lidar_quantum_m: range resolution in metres (readings rounded to it); 0 is exact.
      lidar_stuck: probability, per ray and episode, that the ray is stuck at its first reading all episode.
      sonar_noise_m: the car's ultrasonic readings, Gaussian noise σ in metres.
      sonar_missed_echo: probability that an ultrasonic reading misses its echo (reads the maximum range).
      image_noise: the car's camera views, Gaussian pixel noise σ in grey levels (of 255).
      image_brightness: grey levels added to every pixel (signed).
      image_contrast: contrast factor about mid-grey (1 is unchanged).
      image_blur_px: horizontal motion blur, the length of a box kernel in pixels (0 and 1 are sharp).
    Actuation:
      action_delay_steps: commands take effect this many control steps late (nothing acts before the first).
      action_lag_s: first-order lag of the applied action behind the command, time constant in seconds.
      action_noise: Gaussian noise σ added to each action component, in action units (the action is [-1, 1]).
      actuation_scale: the force limit as a fraction of the nominal one.
    Dynamics, drawn once per episode (domain randomisation; half-widths are fractions of the nominal value):
      mass_rel: robot mass × U(1 − mass_rel, 1 + mass_rel).
      friction_rel: lateral friction × U(1 − friction_rel, 1 + friction_rel).
      restitution: [low, high] of the robot's restitution, drawn uniformly; null keeps the simulator's.
      obstacle_speed_rel: moving obstacles' speed × U(1 − obstacle_speed_rel, 1 + obstacle_speed_rel).
    """

    lidar_noise_m: float = 0.0
    lidar_noise_rel: float = 0.0
    lidar_dropout: float = 0.0
    lidar_quantum_m: float = 0.0
    lidar_stuck: float = 0.0
    sonar_noise_m: float = 0.0
    sonar_missed_echo: float = 0.0
    image_noise: float = 0.0
    image_brightness: float = 0.0
    image_contrast: float = 1.0
    image_blur_px: int = 0
    action_delay_steps: int = 0
    action_lag_s: float = 0.0
    action_noise: float = 0.0
    actuation_scale: float = 1.0
    mass_rel: float = 0.0
    friction_rel: float = 0.0
    restitution: tuple[float, float] | None = None
    obstacle_speed_rel: float = 0.0

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        for name in ("lidar_noise_m", "lidar_noise_rel", "lidar_quantum_m", "sonar_noise_m", "image_noise",
                     "action_lag_s", "action_noise"):
            set_(self, name, _number(name, getattr(self, name), 0.0, math.inf))
        for name in ("lidar_dropout", "lidar_stuck", "sonar_missed_echo"):
            set_(self, name, _number(name, getattr(self, name), 0.0, 1.0))
        for name in ("mass_rel", "friction_rel", "obstacle_speed_rel"):
            set_(self, name, _number(name, getattr(self, name), 0.0, 1.0, open_high=True))
        set_(self, "image_brightness", _number("image_brightness", self.image_brightness, -255.0, 255.0))
        set_(self, "image_contrast", _number("image_contrast", self.image_contrast, 0.0, math.inf))
        set_(self, "actuation_scale", _number("actuation_scale", self.actuation_scale, 0.0, math.inf,
                                              open_low=True))
        for name in ("image_blur_px", "action_delay_steps"):
            set_(self, name, _integer(name, getattr(self, name)))
        set_(self, "restitution", _interval("restitution", self.restitution))

    @property
    def active(self) -> tuple[str, ...]:
        """The options that differ from the unperturbed robot."""
        return tuple(f.name for f in fields(self) if getattr(self, f.name) != f.default)

    @property
    def randomises_dynamics(self) -> bool:
        return any(name in DYNAMICS for name in self.active)


NAMES = tuple(f.name for f in fields(Perturbations))
DEFAULTS = {f.name: f.default for f in fields(Perturbations)}


def unperturbed(value: Any) -> bool:
    """True for ``perturb=`` values that perturb nothing: null, or a mapping of options all at their defaults."""
    if value is None:
        return True
    return isinstance(value, Mapping) and all(k in DEFAULTS and _same(v, DEFAULTS[k]) for k, v in value.items())


def _same(value: Any, default: Any) -> bool:
    if default is None or value is None:
        return value is default
    return not isinstance(value, bool) and isinstance(value, int | float) and float(value) == float(default)


def parse_perturbations(value: Mapping[str, Any] | Perturbations | None, env: str,
                        allowed: Sequence[str]) -> Perturbations | None:
    """``perturb=`` of an env as Perturbations, or None when nothing is perturbed.

    Raises ValueError (one line: the option, its value, what is allowed) on a bad value, and UnknownArgument on an
    unknown option or one that ``env`` does not read.
    """
    if value is None:
        return None
    if isinstance(value, Perturbations):
        parsed = value
    else:
        if not isinstance(value, Mapping):
            raise ValueError(f"perturb={value!r} is invalid; allowed: null or a mapping of {', '.join(allowed)}")
        unknown = sorted(set(value) - set(NAMES))
        if unknown:
            raise UnknownArgument(f"unknown perturbation(s) {unknown}; allowed: {', '.join(NAMES)}", unknown)
        parsed = Perturbations(**dict(value))
    unread = [name for name in parsed.active if name not in allowed]
    if unread:
        raise ValueError(f"perturbation(s) {unread} do not apply to the {env} env; allowed: {', '.join(allowed)}")
    return parsed if parsed.active else None


def _number(name: str, value: Any, low: float, high: float, *, open_low: bool = False,
            open_high: bool = False) -> float:
    bounds = f"{'(' if open_low else '['}{low}, {high}{')' if open_high or high == math.inf else ']'}"
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"perturb.{name}={value!r} is invalid; allowed: a finite number in {bounds}")
    if value < low or value > high or (open_low and value == low) or (open_high and value == high):
        raise ValueError(f"perturb.{name}={value!r} is invalid; allowed: a number in {bounds}")
    return float(value)


def _integer(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"perturb.{name}={value!r} is invalid; allowed: an integer >= 0")
    return int(value)


def _interval(name: str, value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    allowed = "null or [low, high] with 0 <= low <= high <= 1"
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != 2:
        raise ValueError(f"perturb.{name}={value!r} is invalid; allowed: {allowed}")
    lo, hi = value
    ok = all(not isinstance(v, bool) and isinstance(v, int | float) for v in (lo, hi))
    if not ok or not 0.0 <= lo <= hi <= 1.0:
        raise ValueError(f"perturb.{name}={list(value)!r} is invalid; allowed: {allowed}")
    return float(lo), float(hi)
