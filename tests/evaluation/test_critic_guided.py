"""Critic-guided evaluation actions: the best candidate by min Q, deterministic, the plain policy at one candidate."""

import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import ExplorationType, set_exploration_type

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.critic_guided import ActionSelection, CriticGuidedPolicy, selection_policy
from nrnh_torchrl.evaluation.direct import DirectPolicy
from nrnh_torchrl.studies.action_landscape import action_grid, landscape
from tests.evaluation.test_direct_eval import setup


@pytest.fixture(scope="module")
def sac():
    parts, envs = setup("sac")
    parts.obs_dim = envs[0].observation_spec["observation"].shape[-1]
    for env in envs:
        env.close()
    return parts


def act(policy, obs):
    with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
        return policy(TensorDict({"observation": obs}, batch_size=obs.shape[:-1]))["action"]


def observations(parts, n=32):
    return torch.randn(n, parts.obs_dim, generator=torch.Generator().manual_seed(3))


def test_one_candidate_is_the_plain_deterministic_policy(sac):
    obs = observations(sac)
    one = CriticGuidedPolicy(sac, ActionSelection(kind="critic", candidates=1))
    assert torch.equal(act(one, obs), act(sac.eval_policy, obs))
    assert selection_policy(sac, ActionSelection()) is sac.eval_policy


def test_chosen_action_is_valued_at_least_as_the_mean_and_sometimes_above(sac):
    obs = observations(sac)
    policy = CriticGuidedPolicy(sac, ActionSelection(kind="critic", candidates=24, spread=2.0))
    chosen, mean = act(policy, obs), act(sac.eval_policy, obs)
    with torch.no_grad():
        q_chosen = policy.candidate_values(obs, chosen.unsqueeze(0))[0]
        q_mean = policy.candidate_values(obs, mean.unsqueeze(0))[0]
    assert bool((q_chosen >= q_mean - 1e-6).all())
    assert bool((q_chosen > q_mean + 1e-6).any())
    assert bool((chosen.abs() <= 1.0).all())


def test_min_over_the_twin_critics_is_what_ranks(sac):
    obs, policy = observations(sac, 4), CriticGuidedPolicy(sac, ActionSelection(kind="critic"))
    actions = torch.rand(5, 4, 2) * 2 - 1
    with torch.no_grad():
        values = policy.candidate_values(obs, actions)
        each = []
        for i in range(2):
            with sac.loss.qvalue_network_params[i].to_module(sac.loss.qvalue_network):
                each.append(torch.stack([sac.loss.qvalue_network(TensorDict(
                    {"observation": obs, "action": a}, [4]))["state_action_value"].squeeze(-1) for a in actions]))
    assert values.shape == (5, 4)
    assert torch.allclose(values, torch.minimum(*each))
    assert not torch.allclose(each[0], each[1])


def _min_q(parts, obs, actions):
    """min(Q1, Q2) of each action at one observation, straight from the loss's twin Q networks."""
    td = TensorDict({"observation": obs.expand(len(actions), -1), "action": actions}, [len(actions)])
    each = []
    for i in range(2):
        with parts.loss.qvalue_network_params[i].to_module(parts.loss.qvalue_network):
            each.append(parts.loss.qvalue_network(td.clone())["state_action_value"].squeeze(-1))
    return torch.minimum(*each)


def test_action_landscape_ranks_the_grid_by_the_lower_critic(sac):
    """The landscape probe's numbers against the twin critics evaluated directly (action_landscape.py)."""
    grid = action_grid(8)
    for obs in observations(sac, 3):
        with set_exploration_type(ExplorationType.DETERMINISTIC), torch.no_grad():
            row = landscape(CriticGuidedPolicy(sac, ActionSelection(kind="critic")),
                            DirectPolicy(sac.eval_policy, None, None), obs.numpy(), grid)
            q_grid = _min_q(sac, obs, grid)
            action = act(sac.eval_policy, obs)
            q_actor = float(_min_q(sac, obs, action[None])[0])
        assert row["q_best"] == pytest.approx(float(q_grid.max()), abs=1e-5)
        assert row["best_action"] == [round(float(v), 3) for v in grid[int(q_grid.argmax())]]
        assert row["q_range"] == pytest.approx(float(q_grid.max() - q_grid.min()), abs=1e-5) and row["q_range"] > 0
        assert row["q_actor"] == pytest.approx(q_actor, abs=1e-5)
        assert row["action_norm"] == pytest.approx(float(action.norm()), abs=1e-6)


def test_actions_do_not_depend_on_batching(sac):
    obs = observations(sac, 6)
    policy = CriticGuidedPolicy(sac, ActionSelection(kind="critic", candidates=16, seed=4))
    batched = act(policy, obs)
    single = torch.stack([act(policy, o) for o in obs])
    assert torch.allclose(batched, single, atol=1e-6)
    other_seed = CriticGuidedPolicy(sac, ActionSelection(kind="critic", candidates=16, seed=5))
    assert not torch.equal(act(other_seed, obs), batched)


def test_non_sac_checkpoint_is_refused():
    parts, envs = setup("td3")
    for env in envs:
        env.close()
    with pytest.raises(ConfigError, match="needs a SAC checkpoint.*TD3Loss"):
        CriticGuidedPolicy(parts, ActionSelection(kind="critic"))


@pytest.mark.parametrize("cfg, match", [
    ({"kind": "best"}, "kind='best' is invalid; allowed: mean, critic"),
    ({"kind": "critic", "candidates": 0}, "candidates=0 is invalid"),
    ({"kind": "critic", "spread": -1.0}, "spread=-1.0 is invalid"),
    ({"kind": "critic", "n": 3}, r"unknown key\(s\) \['n'\]"),
    # `action_selection=critic` (for `.kind=critic`): Hydra replaces the section with a string
    ("critic", "action_selection='critic' is invalid; allowed: a mapping of kind, candidates"),
    (["ab"], r"action_selection=\['ab'\] is invalid; allowed: a mapping"),
])
def test_bad_settings_are_named(cfg, match):
    with pytest.raises(ConfigError, match=match):
        ActionSelection.from_cfg(cfg)
