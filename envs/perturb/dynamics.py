"""Domain randomisation: per-episode factors on the robot's mass, friction and restitution and on obstacle speed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from envs.perturb.config import Perturbations


@dataclass(frozen=True)
class EpisodeDynamics:
    """One episode's draw: factors on the nominal values (1 is nominal) and a restitution (None: the sim's)."""

    mass: float = 1.0
    friction: float = 1.0
    restitution: float | None = None
    obstacle_speed: float = 1.0


def draw_dynamics(perturb: Perturbations, rng: np.random.Generator) -> EpisodeDynamics:
    """Uniform draws inside each stated range; an option that is off is not drawn (it stays nominal)."""

    def factor(half_width: float) -> float:
        return float(rng.uniform(1.0 - half_width, 1.0 + half_width)) if half_width > 0.0 else 1.0

    restitution = None if perturb.restitution is None else float(rng.uniform(*perturb.restitution))
    return EpisodeDynamics(mass=factor(perturb.mass_rel), friction=factor(perturb.friction_rel),
                           restitution=restitution, obstacle_speed=factor(perturb.obstacle_speed_rel))
