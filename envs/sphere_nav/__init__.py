"""The SphereNav thesis world: the sphere robot env, its scene presets, reward terms and the stage mixture."""

from envs.sphere_nav.env import SphereNavEnv

__all__ = ["SphereNavEnv"]
