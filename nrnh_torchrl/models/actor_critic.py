"""Actor and critic builders shared by the continuous-control algorithms.

All nets are ReLU MLPs (thesis Tables 3-4: "Policy Network ReLU"); torchrl's MLP defaults to Tanh, so the
activation is always passed explicitly.
"""

from __future__ import annotations

from collections.abc import Sequence

from tensordict.nn import NormalParamExtractor, TensorDictModule, TensorDictSequential
from torch import nn
from torchrl.data import TensorSpec
from torchrl.modules import MLP, ProbabilisticActor, TanhModule, TanhNormal, ValueOperator

OBS = "observation"
ACTION = "action"


def relu_mlp(out_features: int, hidden_sizes: Sequence[int], layer_norm: bool = False) -> MLP:
    """A lazily-sized ReLU MLP; several inputs are concatenated along the last dim.

    ``layer_norm`` puts a LayerNorm between each hidden Linear and its ReLU (in neither work: an option for the
    critic, where it is commonly used to keep Q-values bounded at several updates per frame).
    """
    norm = dict(norm_class=nn.LayerNorm, norm_kwargs=[{"normalized_shape": h} for h in hidden_sizes]) \
        if layer_norm else {}
    return MLP(out_features=out_features, num_cells=list(hidden_sizes), activation_class=nn.ReLU, **norm)


def deterministic_actor(action_spec: TensorSpec, hidden_sizes: Sequence[int]) -> TensorDictSequential:
    """μ(s) squashed by tanh into the action bounds (DDPG, TD3)."""
    dim = action_spec.shape[-1]
    return TensorDictSequential(
        TensorDictModule(relu_mlp(dim, hidden_sizes), in_keys=[OBS], out_keys=["param"]),
        TanhModule(in_keys=["param"], out_keys=[ACTION], spec=action_spec),
    )


def tanh_gaussian_actor(action_spec: TensorSpec, hidden_sizes: Sequence[int]) -> ProbabilisticActor:
    """Squashed Gaussian policy (SAC); its deterministic mode is used for evaluation."""
    dim = action_spec.shape[-1]
    net = nn.Sequential(relu_mlp(2 * dim, hidden_sizes), NormalParamExtractor(scale_mapping="biased_softplus_1.0"))
    return ProbabilisticActor(
        TensorDictModule(net, in_keys=[OBS], out_keys=["loc", "scale"]),
        in_keys=["loc", "scale"],
        spec=action_spec,
        distribution_class=TanhNormal,
        distribution_kwargs={"low": action_spec.space.low, "high": action_spec.space.high},
        return_log_prob=False,
    )


def tanh_gaussian_mode(actor: ProbabilisticActor, action_spec: TensorSpec) -> TensorDictSequential:
    """The deterministic action of :func:`tanh_gaussian_actor` without building a distribution per step.

    TanhNormal's deterministic sample is tanh(loc) mapped to the bounds, so evaluation runs the shared
    parameter network and a TanhModule on ``loc`` (same weights, several times cheaper per decision).
    """
    return TensorDictSequential(
        actor.module[0],
        TanhModule(in_keys=["loc"], out_keys=[ACTION], spec=action_spec),
        selected_out_keys=[ACTION],
    )


def q_critic(hidden_sizes: Sequence[int], layer_norm: bool = False) -> ValueOperator:
    """Q(s, a) from the concatenated observation and action (``algo.critic_layer_norm``: see :func:`relu_mlp`)."""
    return ValueOperator(relu_mlp(1, hidden_sizes, layer_norm), in_keys=[OBS, ACTION])


def materialize(example_td: object, *modules: nn.Module) -> None:
    """Run each module once on an example TensorDict so lazy layers get their input sizes."""
    import torch

    with torch.no_grad():
        for module in modules:
            module(example_td.clone())
