"""ConcatViews, CollisionCaseEncoder and TargetDetector inside a TransformedEnv: specs, reset + step, frozen nets."""

import pytest
import torch
from omegaconf import OmegaConf
from torchrl.envs.utils import check_env_specs

from nrnh_torchrl.core.envs import make_env
from nrnh_torchrl.models.cnn import CNN1, CNN2, model_record
from nrnh_torchrl.nrnh.transforms import CollisionCaseEncoder, ConcatViews, TargetDetector
from tests.conftest import CONF

torch.set_num_threads(1)


def car_env(**params):
    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "car_static_c.yaml"))
    cfg["params"].update(params)
    reward = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "nrnh.yaml"))
    return make_env(cfg, reward, seed=0, obs_norm=None)


def snapshot(model):
    return {k: v.clone() for k, v in model.state_dict().items()}


@pytest.mark.parametrize("vector", ["onehot", "probs"])
def test_perception_stack_passes_check_env_specs_and_stays_frozen(vector):
    torch.manual_seed(0)
    cnn2, cnn1 = CNN2(input_size=(50, 50)), CNN1(width=0.25)
    before2, before1 = snapshot(cnn2), snapshot(cnn1)
    env = car_env(success_source="external")
    env.append_transform(ConcatViews(size=(50, 50)))
    env.append_transform(CollisionCaseEncoder(cnn2, vector=vector))
    env.append_transform(TargetDetector(cnn1))
    try:
        check_env_specs(env)
        spec = env.observation_spec
        assert spec["o_co"].shape == (1, 50, 50)
        assert spec["cnn2_case"].dtype == torch.int64 and spec["cnn2_case_vector"].shape == (5,)
        assert spec["cnn1_target"].shape == (1,) and spec["cnn1_target_views"].shape == (3,)
        reset = env.reset()
        for key in ("o_co", "cnn2_case", "cnn2_case_vector", "cnn1_target", "cnn1_target_views"):
            assert key in reset.keys()  # outputs exist at reset, not only after a step
        env.train()  # switching the env (and its transforms) to training mode leaves the nets in eval mode
        td = env.rollout(25)
        nxt = td["next"]
        blocked = nxt["front_blocked"].reshape(-1)
        case = nxt["cnn2_case"].reshape(-1)
        assert torch.all(case[~blocked] == 0) and torch.all(case[blocked] >= 1)
        vec = nxt["cnn2_case_vector"]
        assert torch.allclose(vec.sum(-1), torch.ones(vec.shape[:-1]))
        assert torch.all(vec.argmax(-1) == case)
        assert not nxt["cnn1_target"][~nxt["views_taken"]].any()
        assert not cnn2.training and not cnn1.training
        assert all(not p.requires_grad for p in [*cnn2.parameters(), *cnn1.parameters()])
        for model, before in ((cnn2, before2), (cnn1, before1)):
            assert all(torch.equal(v, before[k]) for k, v in model.state_dict().items())  # BN stats included
    finally:
        env.close()


def test_target_detector_can_end_the_episode_with_the_success_reward(tmp_path):
    class AlwaysTarget(torch.nn.Module):
        def forward(self, x):
            return torch.tensor([[0.0, 5.0]]).expand(x.shape[0], 2)

    env = car_env(success_source="external", camera_trigger="always")
    env.append_transform(TargetDetector(AlwaysTarget(), input_size=(32, 32), terminate=True, success_reward=10.0))
    try:
        check_env_specs(env)
        td = env.rollout(5, break_when_any_done=True)
        assert td.shape == (1,)
        assert td["next", "terminated"].all() and td["next", "reward"].item() == 10.0
    finally:
        env.close()


def test_encoder_loads_a_saved_weights_file_and_rejects_bad_settings(tmp_path):
    model = CNN2(input_size=(50, 50))
    torch.save(model_record(model, "cnn2", {"input_size": [50, 50]}, (50, 50)), tmp_path / "cnn2.pt")
    enc = CollisionCaseEncoder(tmp_path / "cnn2.pt")
    assert not enc.model.training and all(not p.requires_grad for p in enc.model.parameters())
    with pytest.raises(ValueError, match="vector='logits' is invalid; allowed: onehot, probs"):
        CollisionCaseEncoder(model, vector="logits")
