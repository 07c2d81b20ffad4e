"""The perturbations' own random stream, derived from the env's without drawing from it.

An episode's layout, start and goal come from the env's ``np_random``; if the perturbations drew from the same
stream, turning one on would change every later draw, and a perturbed episode would no longer be the same episode
as its unperturbed twin. Deriving a second generator from the first one's state keeps the two apart: the same seed
gives the same scene with or without perturbations, and the same perturbations for the same seed.
"""

from __future__ import annotations

import hashlib

import numpy as np

_TAG = b"envs.perturb"


def episode_generator(parent: np.random.Generator) -> np.random.Generator:
    """A generator determined by ``parent``'s current state; ``parent`` is not advanced."""
    digest = hashlib.sha256(_TAG + repr(parent.bit_generator.state).encode()).digest()
    return np.random.default_rng(np.frombuffer(digest, dtype=np.uint32))
