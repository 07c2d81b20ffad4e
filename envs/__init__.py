"""Gymnasium environments (PyBullet + NumPy only; nothing here imports torch).

Importing this package registers ``SphereNav-v0``, ``SphereNavMixture-v0``, ``UR3Reach-v0`` and ``CarSearch-v0``.
"""

import gymnasium

from envs.sphere_nav.env import SphereNavEnv

__all__ = ["SphereNavEnv"]

if "SphereNav-v0" not in gymnasium.registry:
    gymnasium.register(id="SphereNav-v0", entry_point="envs.sphere_nav.env:SphereNavEnv")

if "SphereNavMixture-v0" not in gymnasium.registry:
    gymnasium.register(id="SphereNavMixture-v0", entry_point="envs.sphere_nav.stage_mixture:StageMixtureEnv")

if "UR3Reach-v0" not in gymnasium.registry:
    gymnasium.register(id="UR3Reach-v0", entry_point="envs.ur3.reach:UR3ReachEnv")

if "CarSearch-v0" not in gymnasium.registry:
    gymnasium.register(id="CarSearch-v0", entry_point="envs.car.search:CarSearchEnv")
