"""The direct evaluator steps the gymnasium env with the same policy and statistics as a TorchRL rollout."""

import torch
from omegaconf import OmegaConf
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

from nrnh_torchrl.algorithms import build_algorithm
from nrnh_torchrl.core.envs import copy_obs_stats, gym_unwrapped, make_env
from nrnh_torchrl.evaluation.direct import DirectPolicy, evaluate_direct
from tests.conftest import CONF


def setup(algo: str):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    cfg["params"]["max_steps"] = 40
    train = make_env(cfg, None, 0, {"enabled": True})
    train.rollout(30)
    parts = build_algorithm(OmegaConf.to_container(OmegaConf.load(CONF / "algo" / f"{algo}.yaml")), train)
    envs = [make_env(cfg, None, 99, {"enabled": True}, frozen_norm=True) for _ in range(2)]
    for env in envs:
        copy_obs_stats(train, env)
    return parts, envs


def test_direct_steps_match_torchrl_steps():
    parts, (a, b) = setup("sac")
    policy = DirectPolicy.for_env(parts.eval_policy, b)
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        a.set_seed(123)  # torchrl resets with the seed here; its next reset continues the stream
        td = a.reset()
        g = gym_unwrapped(b)
        g.reset(seed=123)
        obs, _ = g.reset()
        for _ in range(25):
            td = parts.eval_policy(td)
            action = policy(obs)
            assert torch.allclose(td["action"], torch.as_tensor(action), atol=1e-6)
            td = a.step(td)
            obs, reward, *_ = g.step(action)
            assert abs(float(td["next", "reward"]) - reward) < 1e-4
            td = step_mdp(td)


def test_direct_evaluation_is_deterministic_and_seed_dependent():
    parts, (a, _) = setup("td3")
    first = evaluate_direct(a, parts.eval_policy, 3, seed=5)
    assert first == evaluate_direct(a, parts.eval_policy, 3, seed=5)
    assert first != evaluate_direct(a, parts.eval_policy, 3, seed=6)
    assert all(e.length <= 40 for e in first)
