"""Algorithm registry: ``ALGORITHMS.get(name)(algo_cfg, env) -> AlgorithmParts``.

Adding an algorithm = one module here that registers a builder, plus ``conf/algo/<name>.yaml``.
"""

from nrnh_torchrl.algorithms.base import AlgorithmParts, OptimGroup
from nrnh_torchrl.algorithms.registry import ALGORITHMS, build_algorithm

from nrnh_torchrl.algorithms import ddpg, deep_sarsa, dqn, sac, td3  # noqa: E402,F401  (registration)  isort:skip

__all__ = ["ALGORITHMS", "AlgorithmParts", "OptimGroup", "build_algorithm"]
