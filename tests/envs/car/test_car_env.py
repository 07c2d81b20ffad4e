"""CarSearch-v0 as gymnasium and TorchRL see it: spaces, checks, reward eq. 11, limits, errors, dynamic arena."""

import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium.utils.env_checker import check_env
from omegaconf import OmegaConf
from torchrl.envs.utils import check_env_specs

import envs  # noqa: F401  (registers CarSearch-v0)
from envs.car.search import CarSearchEnv
from nrnh_torchrl.core.envs import make_env
from nrnh_torchrl.core.errors import ConfigError
from tests.car_scenes import head, scene_env
from tests.conftest import CONF, compose_cfg

FORWARD, LEFT, RIGHT, BACK = range(4)


def env_cfg(name):
    return OmegaConf.to_container(OmegaConf.load(CONF / "env" / f"{name}.yaml"))


NRNH = OmegaConf.to_container(OmegaConf.load(CONF / "reward" / "nrnh.yaml"))


@pytest.mark.parametrize("kwargs", [{}, {"action_mode": "continuous", "layout": "car_dynamic",
                                         "operator": {"every_steps": 1}}])
def test_gymnasium_check_env(kwargs):
    env = gym.make("CarSearch-v0", disable_env_checker=True, **kwargs).unwrapped
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            check_env(env, skip_render_check=True)
        assert isinstance(env.observation_space, gym.spaces.Dict)
        assert env.observation_space["views"].shape == (3, 150, 150)
        assert env.observation_space["observation"].shape == (6,)  # ultrasonic + one-hot C_c
    finally:
        env.close()


def test_without_views_the_observation_is_the_vector_alone():
    env = CarSearchEnv(views_in_obs=False, observation=["ultrasonic", "blocked", "collision_bits", "pose"])
    try:
        check_env(env, skip_render_check=True)
        assert isinstance(env.observation_space, gym.spaces.Box) and env.observation_space.shape == (9,)
        obs, info = env.reset(seed=2)
        assert obs[0] == pytest.approx(info["ultrasonic"]) and obs[1] == float(info["front_blocked"])
        assert obs[2:5].tolist() == info["collision_bits"].tolist()
        assert obs[5:7].tolist() == pytest.approx(info["pose"][:2].tolist())
    finally:
        env.close()
    torch_env = make_env({**env_cfg("car_static_a"), "params": {"views_in_obs": False}}, NRNH, seed=0,
                         obs_norm={"enabled": True})
    try:
        check_env_specs(torch_env)
        assert "views" not in torch_env.observation_spec.keys()
    finally:
        torch_env.close()


def test_last_action_feature_is_the_one_hot_of_the_action_just_taken():
    env = CarSearchEnv(views_in_obs=False, observation=["ultrasonic", "last_action"], camera_trigger="never",
                       actions=["left", "forward", "back"], success_source="external")
    try:
        obs, _ = env.reset(seed=0)
        assert obs.shape == (5,) and obs[1:].tolist() == [0.0] * 4  # nothing done yet
        obs, *_ = env.step(2)  # "back", third of the configured actions, is slot 3 of forward/left/right/back
        assert obs[1:].tolist() == [0.0, 0.0, 0.0, 1.0]
        obs, *_ = env.step(0)
        assert obs[1:].tolist() == [0.0, 1.0, 0.0, 0.0]
        obs, _ = env.reset(seed=1)
        assert obs[1:].tolist() == [0.0] * 4
    finally:
        env.close()


@pytest.mark.parametrize("name", ["car_static_b", "dynamic"])
def test_torchrl_check_env_specs_through_make_env(name):
    cfg = compose_cfg([f"env={name}", "reward=nrnh"])
    env = make_env(OmegaConf.to_container(cfg.env, resolve=True), NRNH, seed=0, obs_norm={"enabled": True})
    try:
        check_env_specs(env)
        for key in ("views", "observation", "collision_bits", "collision_case", "target_in_view", "pose", "success",
                    "collision", "front_blocked", "views_taken", "episode_reward_terms"):
            assert key in env.observation_spec.keys()
        assert env.action_spec.shape == (4,)  # one-hot over the four macro actions
        td = env.rollout(6)
        assert td["next", "views"].dtype == torch.uint8
    finally:
        env.close()


def test_dynamic_is_car_dynamic_under_a_short_name():
    short, full = compose_cfg(["env=dynamic"]).env, compose_cfg(["env=car_dynamic"]).env
    assert short.name == "dynamic" and full.name == "car_dynamic"
    assert OmegaConf.to_container(short.params) == OmegaConf.to_container(full.params)
    assert short.params.operator.enabled and short.family == "car" and short.intended_reward == "nrnh"


def test_reward_eq_11_in_free_space_when_blocked_and_on_the_target(tmp_path):
    env = scene_env(tmp_path, [], reward=NRNH["terms"])
    try:
        env.reset(seed=0, options={"pose": [0.4, 1.0, 0.0], "target": [0.1, 0.1]})  # the cube stays behind
        _, r, term, trunc, info = env.step(FORWARD)
        assert r == pytest.approx(-0.1) and not (term or trunc or info["collision"])
        assert info["reward_terms"].tolist() == [0.0, 0.0, -1.0]
        assert info["pose"][0] == pytest.approx(0.65, abs=1e-5)  # 1 s at 0.25 m/s
        for _ in range(5):
            _, r, term, _, info = env.step(FORWARD)
        assert info["front_blocked"] and info["halted"] and r == pytest.approx(-1.0) and not term
        # the sensor head stopped just inside the 25 cm threshold
        assert 0.24 <= info["ultrasonic"] < 0.25
        x_before = info["pose"][0]
        _, _, _, _, info = env.step(FORWARD)
        assert info["pose"][0] == x_before  # a blocked car does not creep forward
        hx, hy = head((0.4, 1.0, 0.0))
        env.reset(seed=0, options={"pose": [0.4, 1.0, 0.0], "target": [hx + 0.5, hy]})
        _, r, term, trunc, info = env.step(FORWARD)
        assert info["success"] and term and not trunc and r == pytest.approx(10.0)
        assert info["target_in_view"].tolist() == [0, 1, 0]
        assert info["episode_reward_terms"].tolist() == [1.0, 0.0, 0.0]
    finally:
        env.close()


def test_weights_are_configurable_and_unknown_terms_rejected(tmp_path):
    env = scene_env(tmp_path, [], reward={"step": {"weight": 0.5}})
    try:
        env.reset(seed=0, options={"pose": [0.4, 1.0, 0.0], "target": [1.9, 1.9]})
        assert env.step(FORWARD)[1] == pytest.approx(-0.5)
        assert env.reward_term_names == ("step",)
    finally:
        env.close()
    with pytest.raises(ValueError, match="'bonus' is not known; allowed: target, collision, step"):
        CarSearchEnv(reward={"bonus": {"weight": 1.0}})


def test_episode_is_truncated_at_max_steps():
    env = CarSearchEnv(layout="car_static_b", max_steps=7, success_source="external", camera_trigger="never")
    try:
        env.reset(seed=3)
        flags = [env.step(LEFT)[3] for _ in range(7)]
        assert flags == [False] * 6 + [True]
    finally:
        env.close()


def test_left_turn_pivots_about_a_quarter_turn_in_free_space(tmp_path):
    env = scene_env(tmp_path, [], camera_trigger="never")
    try:
        env.reset(seed=0, options={"pose": [1.0, 1.0, 0.0], "target": [1.9, 1.9]})
        info = env.step(LEFT)[4]
        assert info["pose"][2] == pytest.approx(math.pi / 2, abs=0.02) and not info["contact"]
        info = env.step(RIGHT)[4]
        assert info["pose"][2] == pytest.approx(0.0, abs=0.03)
        x0 = info["pose"][0]
        info = env.step(BACK)[4]
        assert info["pose"][0] == pytest.approx(x0 - 0.125, abs=2e-3)
    finally:
        env.close()


def test_contact_stops_the_car_at_the_block(tmp_path):
    # reverse into a block behind the car: there is no rear sensor, the body contact stops it
    env = scene_env(tmp_path, [{"center": [0.85, 1.0], "size": [0.1, 0.4]}], camera_trigger="never")
    try:
        env.reset(seed=0, options={"pose": [1.0, 1.0, 0.0], "target": [1.9, 1.9]})
        _, r, _, _, info = env.step(BACK)
        assert info["contact"] and info["collision"] and r == pytest.approx(-1.0)
        rear = info["pose"][0] + 0.08 - 0.1175
        assert 0.90 <= rear <= 0.90 + 0.006  # within one substep of the block's face
    finally:
        env.close()


def test_continuous_actions_map_to_the_macro_bins(tmp_path):
    env = scene_env(tmp_path, [], action_mode="continuous", camera_trigger="never")
    try:
        env.reset(seed=0, options={"pose": [1.0, 1.0, 0.0], "target": [1.9, 1.9]})
        assert env.step(np.array([-0.9], dtype=np.float32))[4]["action_index"] == FORWARD
        assert env.step(np.array([-0.2], dtype=np.float32))[4]["action_index"] == LEFT
        assert env.step(np.array([0.3], dtype=np.float32))[4]["action_index"] == RIGHT
        assert env.step(np.array([1.0], dtype=np.float32))[4]["action_index"] == BACK
        with pytest.raises(ValueError, match="non-finite"):
            env.step(np.array([np.nan], dtype=np.float32))
        with pytest.raises(ValueError, match="outside"):
            env.step(np.array([1.5], dtype=np.float32))
    finally:
        env.close()


def test_bad_actions_and_parameters_are_named():
    env = CarSearchEnv(actions=["forward", "back"], camera_trigger="never")
    try:
        env.reset(seed=0)
        assert env.action_space.n == 2
        with pytest.raises(ValueError, match="out of range; allowed: 0..1 \\(forward, back\\)"):
            env.step(2)
        with pytest.raises(ValueError, match="invalid"):
            env.step(float("nan"))
        with pytest.raises(ValueError, match="reset option 'teleport' is not known"):
            env.reset(options={"teleport": True})
    finally:
        env.close()
    with pytest.raises(ValueError, match="actions: 'jump' is not known; allowed: forward, left, right, back"):
        CarSearchEnv(actions=["forward", "jump"])
    with pytest.raises(ValueError, match="'speeed' is not known"):
        CarSearchEnv(speeed=1.0)
    with pytest.raises(ValueError, match="servo_angles_deg"):
        CarSearchEnv(servo_angles_deg=[90, 15, 165])
    with pytest.raises(ValueError, match="camera_trigger='sometimes' is invalid; allowed: blocked, always, never"):
        CarSearchEnv(camera_trigger="sometimes")
    with pytest.raises(ConfigError, match="layout 'nowhere' is not known"):
        make_env({**env_cfg("car_static_a"), "params": {"layout": "nowhere"}}, None, seed=0)


def test_dynamic_operator_rearranges_blocks_during_the_episode():
    env = CarSearchEnv(layout="car_dynamic", operator={"every_steps": 2, "blocks_per_move": 2}, camera_trigger="never")
    try:
        env.reset(seed=5)
        start = env.blocks
        moved = [env.step(LEFT)[4]["blocks_moved"] for _ in range(6)]
        assert moved[0::2] == [0, 0, 0] and all(m > 0 for m in moved[1::2])
        assert env.blocks != start
        assert all(a == b for a, b in zip(start, env.blocks) if not a.movable)
        env.reset(seed=5)
        assert env.blocks == start  # every episode starts from the layout file
    finally:
        env.close()


def test_seeded_resets_repeat_the_scene():
    env = CarSearchEnv(layout="car_static_c")
    try:
        a = env.reset(seed=11)[1]
        b = env.reset(seed=11)[1]
        c = env.reset(seed=12)[1]
        assert np.array_equal(a["pose"], b["pose"]) and np.array_equal(a["target_position"], b["target_position"])
        assert not np.array_equal(a["pose"], c["pose"])
    finally:
        env.close()


def test_views_are_zero_unless_taken_and_render_modes(tmp_path):
    env = scene_env(tmp_path, [], render_mode="rgb_array")
    try:
        obs, info = env.reset(seed=0, options={"pose": [0.5, 1.0, 0.0], "target": [1.9, 1.9]})
        assert not info["views_taken"] and not obs["views"].any()
        assert env.render().shape == (320, 320, 3)
    finally:
        env.close()
    env = scene_env(tmp_path, [], render_mode="views")
    try:
        env.reset(seed=0, options={"pose": [0.5, 1.0, 0.0], "target": [1.9, 1.9]})
        assert env.render().shape == (150, 450, 3)
    finally:
        env.close()
