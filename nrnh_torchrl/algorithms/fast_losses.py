"""Tensor-level forward passes for torchrl's SAC, TD3 and DDPG losses, for learner speed.

torchrl's loss modules rebuild TensorDicts and swap parameters into modules (``to_module``) several times per
call; for 256x256 MLPs on a CPU that bookkeeping is a large share of an update. The functions here
compute the same maths (same terms, same reductions, same random draws in the same order) directly on the
loss module's own parameter tensors, so optimisers, soft target updates and checkpoints are untouched.

Only the losses whose optimiser group is due are computed: TD3's actor loss is skipped on the updates where
the policy delay keeps the actor still (torchrl computes and discards it), which changes nothing since its
gradient is not used. ``tests/core/test_fast_losses.py`` checks every value and gradient against torchrl's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection

import torch
import torch.nn.functional as F
from tensordict import TensorDictBase
from torch import Tensor, nn
from torch.distributions.utils import _standard_normal
from torchrl.modules import MLP, TanhNormal
from torchrl.objectives import DDPGLoss, LossModule, SACLoss, TD3Loss
from torchrl.objectives.utils import distance_loss
from torchrl.objectives.value import TD0Estimator

from nrnh_torchrl.core.n_step import STEPS_KEY

# one Linear of an MLP: weight, bias, and the (weight, bias) of the LayerNorm after it, or None
Layer = tuple[Tensor, Tensor, tuple[Tensor, Tensor] | None]
Layers = list[Layer]
# (batch, names of the loss entries that are due) -> loss entries
LossFn = Callable[[TensorDictBase, Collection[str]], dict[str, Tensor]]
LAYER_NORM_EPS = 1e-5  # nn.LayerNorm's default, the one the builders use; other eps values are refused


def _layers(params: TensorDictBase, mlp: nn.Module) -> Layers:
    """Each Linear of a torchrl ``MLP`` (and the LayerNorm after it, if any), read from its parameter TensorDict.

    The module gives the structure: a LayerNorm's parameters are also called weight and bias.
    """
    kids = list(mlp)
    layers: Layers = []
    for i, kid in enumerate(kids):
        if isinstance(kid, nn.Linear):
            linear = params.get(str(i))
            norm = None
            if i + 1 < len(kids) and isinstance(kids[i + 1], nn.LayerNorm):
                norm_params = params.get(str(i + 1))
                norm = (norm_params.get("weight"), norm_params.get("bias"))
            layers.append((linear.get("weight"), linear.get("bias"), norm))
    return layers


def _critic(params: TensorDictBase, network: nn.Module) -> Layers:
    """Layers of a ``ValueOperator(MLP)`` (single or stacked) from its parameter TensorDict."""
    return _layers(params.get("module"), network.module)


class _SafeTanh(torch.autograd.Function):
    """tanh clamped one float resolution inside ±1, with the unclamped tanh derivative at the clamped output:
    torchrl's ``safetanh_noeps``, bit for bit. A ``ctx``-style Function, because torch binds the arguments of
    the ``setup_context`` style (torchrl's) through ``inspect.signature`` on every call, a noticeable cost in
    each SAC update of a small network."""

    @staticmethod
    def forward(ctx: torch.autograd.function.FunctionCtx, u: Tensor) -> Tensor:  # noqa: D102
        lim = 1.0 - torch.finfo(u.dtype).resolution
        out = u.tanh().clamp(-lim, lim)
        ctx.save_for_backward(out)
        return out

    @staticmethod
    def backward(ctx: torch.autograd.function.FunctionCtx, grad: Tensor) -> Tensor:  # noqa: D102
        (out,) = ctx.saved_tensors
        return grad * (1 - out.pow(2))


def _mlp(layers: Layers, x: Tensor) -> Tensor:
    """ReLU MLP (no activation after the last layer), as :func:`nrnh_torchrl.models.actor_critic.relu_mlp`;
    a hidden layer with a LayerNorm normalises before its ReLU, as torchrl's MLP orders them."""
    last = len(layers) - 1
    for i, (w, b, norm) in enumerate(layers):
        x = F.linear(x, w, b)
        if i < last:
            if norm is not None:
                x = F.layer_norm(x, (x.shape[-1],), norm[0], norm[1], LAYER_NORM_EPS)
            x = torch.relu(x)
    return x


def _net(layers: Layers, i: int) -> Layers:
    """Net ``i`` of stacked layers (tensors, or the tuples ``unbind`` made of them)."""
    return [(w[i], b[i], None if n is None else (n[0][i], n[1][i])) for w, b, n in layers]


def _unbind(layers: Layers) -> list[tuple]:
    """Every stacked tensor split into per-net views by one ``unbind`` each (one stack op in backward)."""
    return [(w.unbind(0), b.unbind(0), None if n is None else (n[0].unbind(0), n[1].unbind(0))) for w, b, n in layers]


def _mlp_stack(layers: Layers, x: Tensor) -> Tensor:
    """N stacked ReLU MLPs (weights [N, out, in]) on a shared input [B, in] -> [N, B, out].

    Each net runs on ``unbind`` views of the stacked parameters. One ``baddbmm`` per layer is no
    faster with 1 thread and slower with 2 threads when the other core is busy.
    """
    per_net = _unbind(layers)
    return torch.stack([_mlp(_net(per_net, i), x) for i in range(len(layers[0][0]))])


def _is_relu_mlp(module: nn.Module) -> bool:
    """True for the torchrl MLPs our builders make: Linear, [LayerNorm,] ReLU repeated, Linear last."""
    if not isinstance(module, MLP):
        return False
    kids = list(module)
    i = 0
    while i < len(kids) - 1:
        if not isinstance(kids[i], nn.Linear):
            return False
        i += 1
        if isinstance(kids[i], nn.LayerNorm):
            norm = kids[i]
            if not norm.elementwise_affine or norm.bias is None or norm.eps != LAYER_NORM_EPS \
                    or len(norm.normalized_shape) != 1:
                return False
            i += 1
        if i >= len(kids) or type(kids[i]) is not nn.ReLU:
            return False
        i += 1
    return i == len(kids) - 1 and isinstance(kids[-1], nn.Linear)


def _td0_target(batch: TensorDictBase, next_value: Tensor, gamma: Tensor) -> Tensor:
    """r + γ^k (1 − terminated) V(s'), as torchrl's TD(0) estimator (which bootstraps through truncation);
    k = ``steps_to_next_obs`` for n-step transitions (``algo.n_step``), else 1."""
    nxt = batch.get("next")
    not_terminated = (~nxt.get("terminated")).int()
    reward = nxt.get("reward")
    steps = batch.get(STEPS_KEY, None)
    if steps is not None:
        gamma = gamma ** steps.view_as(reward)
    return (reward + gamma * not_terminated * next_value).squeeze(-1)


def _normal_log_prob(u: Tensor, loc: Tensor, scale: Tensor) -> Tensor:
    """torch.distributions.Normal.log_prob, elementwise."""
    return -((u - loc) ** 2) / (2 * scale**2) - scale.log() - math.log(math.sqrt(2 * math.pi))


def _detached(layers: Layers) -> Layers:
    return [(w.detach(), b.detach(), None if n is None else (n[0].detach(), n[1].detach())) for w, b, n in layers]


def _check_plain(loss: LossModule) -> bool:
    """The fast paths assume mean reduction and TD(0) targets."""
    return loss.reduction == "mean" and isinstance(loss._value_estimator, TD0Estimator)


def _refuse_priority_weights(loss: LossModule, batch: TensorDictBase) -> None:
    """The fast paths do not weight by replay priority (the prioritized samplers do not load here anyway)."""
    if loss.use_prioritized_weights in (True, "auto") and batch.get(loss.tensor_keys.priority_weight, None) is not None:
        raise ValueError("the batch carries priority weights, which algo.fast_losses ignores: "
                         "set algo.fast_losses=false to use torchrl's loss module")


def sac_losses(loss: SACLoss) -> LossFn | None:
    """Fast SAC v2 (no value net) losses; ``None`` when the loss is configured beyond what this covers."""
    actor_td = loss.actor_network.module[0]
    net = actor_td.module
    if loss._version != 2 or not _check_plain(loss) or loss.skip_done_states:
        return None
    if not _is_relu_mlp(net[0]) or not _is_relu_mlp(loss.qvalue_network.module):
        return None
    if actor_td.in_keys != ["observation"] or loss.qvalue_network.in_keys != ["observation", "action"]:
        return None
    extractor = net[1]
    dist_kwargs = dict(loss.actor_network.module[1].distribution_kwargs)
    low, high = dist_kwargs.get("low", -1.0), dist_kwargs.get("high", 1.0)
    trivial = bool((torch.as_tensor(low) == -1).all() and (torch.as_tensor(high) == 1).all())
    actor_layers = _layers(loss.actor_network_params.get(("module", "0", "module", "0")), net[0])
    critic = loss.qvalue_network
    q_layers = _critic(loss.qvalue_network_params, critic)
    q_target = _critic(loss.target_qvalue_network_params, critic)

    def policy(obs: Tensor) -> tuple[Tensor, Tensor]:
        """A reparameterised TanhNormal draw and its log-probability (TanhNormal.rsample_and_log_prob's maths)."""
        loc, scale = extractor(_mlp(actor_layers, obs))
        if not trivial:
            return TanhNormal(loc, scale, **dist_kwargs).rsample_and_log_prob()
        u = loc + _standard_normal(loc.shape, dtype=loc.dtype, device=loc.device) * scale  # Normal.rsample
        log_det = 2.0 * (math.log(2.0) - u - F.softplus(-2.0 * u))  # TanhTransform.log_abs_det_jacobian
        return _SafeTanh.apply(u), _normal_log_prob(u, loc, scale).sum(-1) - log_det.sum(-1)

    def compute(batch: TensorDictBase, due: Collection[str]) -> dict[str, Tensor]:
        _refuse_priority_weights(loss, batch)
        obs, nxt = batch.get("observation"), batch.get("next")
        alpha = loss._alpha
        out: dict[str, Tensor] = {}
        # torchrl order: the critic's target draw first, then the actor's draw (same RNG stream)
        if "loss_qvalue" in due:
            with torch.no_grad():
                next_obs = nxt.get("observation")
                next_action, next_log_prob = policy(next_obs)
                q_next = _mlp_stack(q_target, torch.cat([next_obs, next_action], -1))
                next_value = (q_next - alpha * next_log_prob.unsqueeze(-1)).min(0)[0]
                target = _td0_target(batch, next_value, loss.value_estimator.gamma)
            q = _mlp_stack(q_layers, torch.cat([obs, batch.get("action")], -1)).squeeze(-1)
            out["loss_qvalue"] = distance_loss(q, target.expand_as(q), loss.loss_function).sum(0).mean()
        if "loss_actor" in due or "loss_alpha" in due:
            action, log_prob = policy(obs)
            q_pi = _mlp_stack(_detached(q_layers), torch.cat([obs, action], -1))
            out["loss_actor"] = (alpha * log_prob - q_pi.min(0)[0].squeeze(-1)).mean()
            log_prob = log_prob.detach()
            out["loss_alpha"] = (-loss.log_alpha * (log_prob + loss.target_entropy)).mean()
            out["alpha"] = alpha
            out["entropy"] = -log_prob.mean()
        return out

    return compute


def _deterministic_actor(loss: TD3Loss | DDPGLoss) -> Callable[[Layers, Tensor], Tensor] | None:
    """μ(s) = bounds(tanh(MLP(s))) for our deterministic actor, or ``None`` if the actor is something else."""
    seq = loss.actor_network
    mlp_td, tanh = seq.module[0], seq.module[1]
    if not _is_relu_mlp(mlp_td.module) or mlp_td.in_keys != ["observation"] or tanh.clamp:
        return None
    low, high = tanh.action_low, tanh.action_high
    non_trivial = bool(tanh.non_trivial["action"])

    def act(layers: Layers, obs: Tensor) -> Tensor:
        a = _mlp(layers, obs).tanh()
        return low + (high - low) * (a + 1) / 2 if non_trivial else a

    return act


def _deterministic_nets(loss: LossModule, critic: str) -> tuple | None:
    """TD3 / DDPG's actor function and the layers of the actor, critic and their targets; None when the loss is not
    the plain shape the fast path handles (``critic``: the loss's critic name, ``qvalue`` or ``value``)."""
    act = _deterministic_actor(loss)
    network = getattr(loss, f"{critic}_network")
    if act is None or not _check_plain(loss) or network.in_keys != ["observation", "action"]:
        return None
    if not _is_relu_mlp(network.module):
        return None
    prefix = ("module", "0", "module")
    mlp = loss.actor_network.module[0].module
    actor = _layers(loss.actor_network_params.get(prefix), mlp)
    actor_target = _layers(loss.target_actor_network_params.get(prefix), mlp)
    q = _critic(getattr(loss, f"{critic}_network_params"), network)
    q_target = _critic(getattr(loss, f"target_{critic}_network_params"), network)
    return act, actor, actor_target, q, q_target


def td3_losses(loss: TD3Loss) -> LossFn | None:
    """Fast TD3 losses: target smoothing noise, clipped double Q, actor on the first critic."""
    nets = _deterministic_nets(loss, "qvalue")
    if nets is None:
        return None
    act, actor_layers, actor_target, q_layers, q_target = nets

    def compute(batch: TensorDictBase, due: Collection[str]) -> dict[str, Tensor]:
        _refuse_priority_weights(loss, batch)
        obs, action, nxt = batch.get("observation"), batch.get("action"), batch.get("next")
        out: dict[str, Tensor] = {}
        if "loss_actor" in due:  # torchrl computes the actor loss first; it draws nothing
            a = act(actor_layers, obs)
            q0 = _detached(_net(q_layers, 0))
            out["loss_actor"] = -_mlp(q0, torch.cat([obs, a], -1)).squeeze(-1).mean()
        noise = (torch.randn_like(action) * loss.policy_noise).clamp(-loss.noise_clip, loss.noise_clip)
        with torch.no_grad():
            next_obs = nxt.get("observation")
            next_action = (act(actor_target, next_obs) + noise).clamp(
                loss.min_action, loss.max_action
            )
            q_next = _mlp_stack(q_target, torch.cat([next_obs, next_action], -1))
            target = _td0_target(batch, q_next.squeeze(-1).min(0)[0].unsqueeze(-1), loss.value_estimator.gamma)
        q = _mlp_stack(q_layers, torch.cat([obs, action], -1)).squeeze(-1)
        out["loss_qvalue"] = distance_loss(q, target.expand_as(q), loss.loss_function).sum(0).mean()
        return out

    return compute


def ddpg_losses(loss: DDPGLoss) -> LossFn | None:
    """Fast DDPG losses: one critic, target actor and target critic for the TD(0) target."""
    nets = _deterministic_nets(loss, "value")
    if nets is None:
        return None
    act, actor_layers, actor_target, q_layers, q_target = nets

    def compute(batch: TensorDictBase, due: Collection[str]) -> dict[str, Tensor]:
        _refuse_priority_weights(loss, batch)
        obs, nxt = batch.get("observation"), batch.get("next")
        out: dict[str, Tensor] = {}
        if "loss_actor" in due:
            a = act(actor_layers, obs)
            q = _mlp(_detached(q_layers), torch.cat([obs, a], -1))
            out["loss_actor"] = -q.squeeze(-1).mean()
        if "loss_value" in due:
            with torch.no_grad():
                next_obs = nxt.get("observation")
                next_action = act(actor_target, next_obs)
                q_next = _mlp(q_target, torch.cat([next_obs, next_action], -1))
                target = _td0_target(batch, q_next, loss.value_estimator.gamma)
            pred = _mlp(q_layers, torch.cat([obs, batch.get("action")], -1)).squeeze(-1)
            out["loss_value"] = distance_loss(pred, target, loss.loss_function).mean()
        return out

    return compute
