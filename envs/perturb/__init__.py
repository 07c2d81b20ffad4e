"""Perturbations toward hardware: sensor noise and faults, actuation delay and lag, domain randomisation.

Every perturbation is an env option (``perturb={...}`` of SphereNav and CarSearch), off by default, so every
published number is unchanged. They live in the env rather than in TorchRL transforms so that every client of
the gymnasium envs (TorchRL, Stable-Baselines3, the torch-free deploy loop) sees the same perturbed robot, and so
that dynamics randomisation, which no observation transform can express, sits beside the rest.
"""
