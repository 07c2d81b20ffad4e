"""The car env as the tri-fold networks see it: CNN2 in the loop (paper Fig. 1) or the simulator's ground truth.

With CNN2 the env's own observation is the ultrasonic reading alone; TorchRL transforms add the perceived
collision case: ``ConcatViews`` (views → O_co), ``CollisionCaseEncoder`` (frozen CNN2 → ``cnn2_case`` and its
5-vector) and ``CatTensors`` (``observation`` ← [ultrasonic, case vector]). Without it the env reports the true
case as a one-hot in ``observation``. Either way the agent reads one ``observation`` vector, so the stock TorchRL
losses of the "-m" variants need no change.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from pathlib import Path

from torchrl.envs import CatTensors, TransformedEnv

from nrnh_torchrl.core.envs import make_env
from nrnh_torchrl.models.cnn import load_model
from nrnh_torchrl.nrnh.transforms import CollisionCaseEncoder, ConcatViews

GROUND_TRUTH_CASE_KEY = "collision_case"
CNN2_CASE_KEY = "cnn2_case"


def case_key(cnn2: Path | None) -> str:
    """Where the acting policies read the collision case C_c."""
    return GROUND_TRUTH_CASE_KEY if cnn2 is None else CNN2_CASE_KEY


def car_env_config(env_cfg: Mapping, action_space: str, cnn2: Path | None) -> dict:
    """The env config with the action mode of the DRL algorithm and the observation the agent should get."""
    cfg = copy.deepcopy(dict(env_cfg))
    params = dict(cfg["params"])
    params["action_mode"] = "discrete" if action_space == "discrete" else "continuous"
    features = [f for f in params["observation"] if f != "collision_case"]
    if "ultrasonic" not in features:
        features.insert(0, "ultrasonic")
    params["observation"] = features if cnn2 is not None else [*features, "collision_case"]
    params["views_in_obs"] = cnn2 is not None
    cfg["params"] = params
    return cfg


def make_car_env(env_cfg: Mapping, reward_cfg: Mapping | None, seed: int, cnn2: Path | None) -> TransformedEnv:
    """TorchRL car env for the tri-fold phases (``env_cfg`` already through :func:`car_env_config`)."""
    env = make_env(env_cfg, reward_cfg, seed, obs_norm=None)
    if cnn2 is not None:
        model, record = load_model(cnn2)
        env.append_transform(ConcatViews(size=record.get("input_size")))
        env.append_transform(CollisionCaseEncoder(model))
        env.append_transform(CatTensors(["observation", "cnn2_case_vector"], "observation", del_keys=False,
                                        sort=False))
    return env
