"""SSL / USL / DRL loss modules against hand-computed values, gradient routing, soft updates and set_keys."""

from __future__ import annotations

import math

import pytest
import torch
from tensordict import TensorDict
from tensordict.nn import TensorDictModule
from torch import nn

from nrnh_torchrl.nrnh.losses import NRNHDRLLoss, SSLLoss, USLLoss
from nrnh_torchrl.nrnh.losses.twin import soft_update_


class _Critic(nn.Module):
    def __init__(self, w_obs: float, w_act: float) -> None:
        super().__init__()
        self.lin = nn.Linear(2, 1, bias=False)
        with torch.no_grad():
            self.lin.weight.copy_(torch.tensor([[w_obs, w_act]]))

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        return self.lin(torch.cat([obs, act], -1))


def _actor(w: float) -> TensorDictModule:
    lin = nn.Linear(1, 1, bias=False)
    with torch.no_grad():
        lin.weight.fill_(w)
    return TensorDictModule(nn.Sequential(lin, nn.Tanh()), in_keys=["observation"], out_keys=["action"])


def _critic(w_obs: float, w_act: float) -> TensorDictModule:
    return TensorDictModule(_Critic(w_obs, w_act), in_keys=["observation", "action"], out_keys=["state_action_value"])


def _batch(reward: float = -0.1, terminated: bool = False, prefix: str = "") -> TensorDict:
    return TensorDict({
        prefix + "observation": torch.tensor([[1.0]]),
        "action": torch.tensor([[0.5]]),
        ("next", prefix + "observation"): torch.tensor([[2.0]]),
        ("next", "reward"): torch.tensor([[reward]]),
        ("next", "terminated"): torch.tensor([[terminated]]),
        ("next", "done"): torch.tensor([[terminated]]),
    }, batch_size=[1])


# actor w = 0.5 -> a_p = tanh(0.5); critic Q = obs + 2 a; real critic Q' = 0.5 obs + a; real actor w = 0.25
A_P = math.tanh(0.5)
Q_P = 1.0 + 2.0 * A_P


def _twin(cls: type, **kw: object) -> object:
    return cls(_actor(0.5), _critic(1.0, 2.0), _actor(0.25), _critic(0.5, 1.0), gamma=0.9, tau=0.1, **kw)


def test_ssl_loss_matches_eqs_1_and_2():
    loss = SSLLoss(_actor(0.5), _critic(1.0, 2.0), _critic(0.5, 1.0), tau=0.1)
    out = loss(_batch())
    q_r = 0.5 * 1.0 + 1.0 * 0.5
    assert out["loss_critic"].item() == pytest.approx((q_r - Q_P) ** 2, rel=1e-6)
    assert out["loss_actor"].item() == pytest.approx(-Q_P, rel=1e-6)
    assert out["quality_gap"].item() == pytest.approx(abs(q_r - Q_P), rel=1e-6)
    # a_p = 0.46 is in the bin [0, 0.5), a_r = 0.5 in [0.5, 1]: different macro actions
    assert out["action_agreement"].item() == 0.0


def test_usl_loss_matches_eq_6_without_reward():
    out = _twin(USLLoss)(_batch(reward=5.0))
    q_r = 0.5 * 2.0 + math.tanh(0.25 * 2.0)
    assert out["loss_critic"].item() == pytest.approx((Q_P - 0.9 * q_r) ** 2, rel=1e-6)
    assert out["loss_actor"].item() == pytest.approx(-Q_P, rel=1e-6)


def test_drl_loss_matches_eq_12_on_the_taken_action_and_masks_terminal_states():
    q_r = 0.5 * 2.0 + math.tanh(0.5)
    q_taken = 1.0 + 2.0 * 0.5
    out = _twin(NRNHDRLLoss)(_batch(reward=-0.1))
    assert out["loss_critic"].item() == pytest.approx((q_taken - (-0.1 + 0.9 * q_r)) ** 2, rel=1e-6)
    out = _twin(NRNHDRLLoss)(_batch(reward=10.0, terminated=True))
    assert out["loss_critic"].item() == pytest.approx((q_taken - 10.0) ** 2, rel=1e-6)
    literal = _twin(NRNHDRLLoss, mask_terminal=False, critic_action="predicted")(_batch(reward=10.0, terminated=True))
    assert literal["loss_critic"].item() == pytest.approx((Q_P - (10.0 + 0.9 * q_r)) ** 2, rel=1e-6)


@pytest.mark.parametrize("make", [
    lambda w: SSLLoss(_actor(0.5), _critic(1.0, 2.0), _critic(0.5, 1.0), imitation_weight=w),
    lambda w: _twin(USLLoss, imitation_weight=w),
    lambda w: _twin(NRNHDRLLoss, imitation_weight=w),
])
def test_imitation_term_adds_weight_times_squared_gap_to_the_replayed_action(make):
    # a_r (the replayed action) = 0.5, a_p = tanh(0.5); 0 keeps the paper's actor loss exactly
    plain, pulled = make(0.0)(_batch()), make(3.0)(_batch())
    gap = (A_P - 0.5) ** 2
    assert plain["loss_actor"].item() == pytest.approx(-Q_P, rel=1e-6)
    assert pulled["loss_actor"].item() == pytest.approx(-Q_P + 3.0 * gap, rel=1e-6)
    assert pulled["imitation"].item() == pytest.approx(gap, rel=1e-6)
    loss = make(3.0)
    loss(_batch())["loss_actor"].backward()
    assert {n for n, g in _grads(loss).items() if g} == {n for n in _grads(loss) if n.startswith("actor.")}
    with pytest.raises(ValueError, match="imitation_weight=-1.0 is invalid; allowed: a number >= 0"):
        make(-1.0)


def _grads(module: nn.Module) -> dict[str, bool]:
    return {n: p.grad is not None and bool(p.grad.abs().sum() > 0) for n, p in module.named_parameters()}


@pytest.mark.parametrize("make", [
    lambda: SSLLoss(_actor(0.5), _critic(1.0, 2.0), _critic(0.5, 1.0)),
    lambda: _twin(USLLoss),
    lambda: _twin(NRNHDRLLoss),
])
def test_critic_loss_trains_the_predicted_critic_only_and_actor_loss_the_actor_only(make):
    loss = make()
    loss(_batch())["loss_critic"].backward()
    grads = _grads(loss)
    assert {n for n, g in grads.items() if g} == {n for n in grads if n.startswith("critic.")}
    loss.zero_grad(set_to_none=True)
    loss(_batch())["loss_actor"].backward()
    grads = _grads(loss)
    assert {n for n, g in grads.items() if g} == {n for n in grads if n.startswith("actor.")}
    assert all(not p.requires_grad for n, p in loss.named_parameters() if n.startswith("real_"))


def test_soft_update_is_eq_3_and_moves_only_the_real_networks():
    loss = _twin(USLLoss)
    before_pred = loss.critic.module.lin.weight.clone()
    loss.soft_update()
    assert torch.allclose(loss.real_critic.module.lin.weight, 0.1 * torch.tensor([[1.0, 2.0]]) + 0.9 * torch.tensor(
        [[0.5, 1.0]]))
    assert loss.real_actor.module[0].weight.item() == pytest.approx(0.1 * 0.5 + 0.9 * 0.25)
    assert torch.equal(loss.critic.module.lin.weight, before_pred)
    a, b = nn.Linear(2, 2), nn.Linear(2, 2)
    expected = 0.3 * b.weight.detach() + 0.7 * a.weight.detach()
    soft_update_(a, b, 0.3)
    assert torch.allclose(a.weight, expected)


def test_set_keys_reads_other_tensordict_entries():
    loss = SSLLoss(_actor(0.5), TensorDictModule(_Critic(1.0, 2.0), in_keys=["obs", "action"],
                                                  out_keys=["state_action_value"]), _critic(0.5, 1.0))
    loss.actor = TensorDictModule(loss.actor.module, in_keys=["obs"], out_keys=["action"])
    loss.real_critic = TensorDictModule(loss.real_critic.module, in_keys=["obs", "action"],
                                        out_keys=["state_action_value"])
    loss.set_keys(observation="obs")
    out = loss(_batch().rename_key_("observation", "obs"))
    assert out["loss_actor"].item() == pytest.approx(-Q_P, rel=1e-6)
    with pytest.raises(ValueError, match="not an accepted tensordict key"):
        loss.set_keys(bogus="x")


def test_bad_hyper_parameters_are_refused():
    with pytest.raises(ValueError, match="tau=0"):
        SSLLoss(_actor(0.5), _critic(1.0, 2.0), _critic(0.5, 1.0), tau=0)
    with pytest.raises(ValueError, match="critic_action='both' is invalid"):
        _twin(USLLoss, critic_action="both")
