"""The tensor-level SAC/TD3/DDPG losses equal torchrl's loss modules: values and gradients, same seed."""

from __future__ import annotations

import pytest
import torch
from omegaconf import OmegaConf

from nrnh_torchrl.algorithms import build_algorithm
from tests.conftest import CONF

B = 64


def _batch(env, terminated_every: int = 5):
    g = torch.Generator().manual_seed(1)
    td = env.fake_tensordict().expand(B).clone()
    obs_dim, act_dim = td["observation"].shape[-1], td["action"].shape[-1]
    td["observation"] = torch.randn(B, obs_dim, generator=g)
    td["next", "observation"] = torch.randn(B, obs_dim, generator=g)
    td["action"] = torch.rand(B, act_dim, generator=g) * 2 - 1
    td["next", "reward"] = torch.randn(B, 1, generator=g)
    done = (torch.arange(B) % terminated_every == 0).unsqueeze(-1)
    td["next", "done"] = done
    td["next", "terminated"] = done.clone()
    return td.select("observation", "action", ("next", "observation"), ("next", "reward"), ("next", "done"),
                     ("next", "terminated"))


def _grads(loss_module, value: torch.Tensor) -> list[torch.Tensor]:
    params = [p for p in loss_module.parameters() if p.requires_grad]
    grads = torch.autograd.grad(value, params, allow_unused=True, retain_graph=True)
    return [torch.zeros_like(p) if g is None else g for p, g in zip(params, grads)]


@pytest.mark.parametrize("layer_norm", [False, True], ids=["plain", "critic_layer_norm"])
@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_fast_losses_match_torchrl(stage1_env, algo, layer_norm):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / f"{algo}.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    cfg["critic_layer_norm"] = layer_norm
    parts = build_algorithm(cfg, stage1_env)
    assert parts.fast_losses is not None
    critic = parts.loss.value_network if algo == "ddpg" else parts.loss.qvalue_network
    norms = [m for m in critic.modules() if isinstance(m, torch.nn.LayerNorm)]
    assert len(norms) == (2 if layer_norm else 0)  # the critic's two hidden layers
    assert not any(isinstance(m, torch.nn.LayerNorm) for m in parts.loss.actor_network.modules())
    batch = _batch(stage1_env)
    if layer_norm:  # LayerNorm starts as the identity affine map: move it, so skipping its scale would show
        torch.manual_seed(5)
        with torch.no_grad():
            for p in parts.loss.parameters():
                p.add_(torch.randn_like(p) * 0.3)
    torch.manual_seed(3)
    ref = parts.loss(batch.clone())
    keys = [k for g in parts.groups.values() for k in g.loss_keys]
    torch.manual_seed(3)
    fast = parts.fast_losses(batch.clone(), set(keys))
    for key in keys:
        torch.testing.assert_close(fast[key], ref[key], msg=key)
        for a, b in zip(_grads(parts.loss, fast[key]), _grads(parts.loss, ref[key]), strict=True):
            torch.testing.assert_close(a, b, msg=key)
    for key in set(fast) - set(keys):  # logged extras (SAC's alpha, entropy)
        torch.testing.assert_close(fast[key], ref[key], msg=key)


def test_a_layer_norm_the_fast_path_does_not_know_falls_back_to_torchrl(stage1_env):
    """A LayerNorm with another eps is not computed wrongly: the fast path declines and torchrl's loss is used."""
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / "sac.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    cfg["critic_layer_norm"] = True
    parts = build_algorithm(cfg, stage1_env)
    for m in parts.loss.qvalue_network.modules():
        if isinstance(m, torch.nn.LayerNorm):
            m.eps = 1e-3
    from nrnh_torchrl.algorithms.fast_losses import sac_losses

    assert sac_losses(parts.loss) is None


def test_td3_critic_only_update_draws_the_same_noise(stage1_env):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / "td3.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    parts = build_algorithm(cfg, stage1_env)
    batch = _batch(stage1_env)
    torch.manual_seed(4)
    ref = parts.loss(batch.clone())
    torch.manual_seed(4)
    fast = parts.fast_losses(batch.clone(), {"loss_qvalue"})
    assert set(fast) == {"loss_qvalue"}
    torch.testing.assert_close(fast["loss_qvalue"], ref["loss_qvalue"])


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg"])
def test_fast_path_is_the_default_and_the_stock_loss_one_override_away(stage1_env, algo):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / f"{algo}.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    assert build_algorithm(cfg, stage1_env).fast_losses is not None
    cfg["fast_losses"] = False
    assert build_algorithm(cfg, stage1_env).fast_losses is None


def test_fast_soft_update_matches_torchrl(stage1_env):
    from torchrl.objectives import SoftUpdate

    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / "td3.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    losses = []
    for fast in (True, False):
        torch.manual_seed(0)
        parts = build_algorithm(cfg, stage1_env)
        updater = parts.target_updater if fast else SoftUpdate(parts.loss, tau=float(cfg["tau"]))
        torch.manual_seed(1)
        with torch.no_grad():
            for p in parts.loss.parameters():
                p.add_(torch.randn_like(p))
        start = {k: v.clone() for k, v in parts.loss.state_dict().items()}
        updater.step()
        updater.step()
        losses.append(parts.loss.state_dict())
    for k, v in losses[0].items():
        torch.testing.assert_close(v, losses[1][k], msg=k)
    assert any(not torch.equal(start[k], v) for k, v in losses[0].items())


@pytest.mark.parametrize("algo", ["sac", "td3"])
def test_fast_losses_follow_a_loaded_checkpoint(stage1_env, algo):
    """The cached parameter lists are the loss module's own tensors, which load_state_dict fills in place."""
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / f"{algo}.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    torch.manual_seed(0)
    parts = build_algorithm(cfg, stage1_env)
    torch.manual_seed(1)
    other = build_algorithm(cfg, stage1_env)
    parts.loss.load_state_dict(other.loss.state_dict())
    batch = _batch(stage1_env)
    keys = {k for g in parts.groups.values() for k in g.loss_keys}
    for key in keys:
        torch.manual_seed(2)
        ours = parts.fast_losses(batch.clone(), keys)[key]
        torch.manual_seed(2)
        torch.testing.assert_close(ours, other.loss(batch.clone())[key], msg=key)


def test_priority_weights_are_refused(stage1_env):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "algo" / "td3.yaml"))
    cfg["hidden_sizes"] = [32, 32]
    cfg["fast_losses"] = True
    parts = build_algorithm(cfg, stage1_env)
    batch = _batch(stage1_env)
    batch[parts.loss.tensor_keys.priority_weight] = torch.ones(B)
    with pytest.raises(ValueError, match="fast_losses=false"):
        parts.fast_losses(batch, {"loss_qvalue"})


def test_safe_tanh_is_torchrls_bit_for_bit():
    """The fast path's own safe tanh: torchrl's values and gradients, saturated inputs included."""
    from torchrl.modules.distributions.utils import safetanh_noeps

    from nrnh_torchrl.algorithms.fast_losses import _SafeTanh

    u = (torch.randn(512, 2, generator=torch.Generator().manual_seed(0)) * 10).requires_grad_()
    grad_out = torch.randn(512, 2, generator=torch.Generator().manual_seed(1))
    ours, ref = _SafeTanh.apply(u), safetanh_noeps(u)
    assert (ref.abs() == 1 - torch.finfo(u.dtype).resolution).any()  # the clamp was exercised
    assert torch.equal(ours, ref)
    assert torch.equal(torch.autograd.grad(ours, u, grad_out)[0], torch.autograd.grad(ref, u, grad_out)[0])
