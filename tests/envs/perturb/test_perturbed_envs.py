"""Perturbations inside the envs: off changes nothing, the same seed gives the same scene with or without them,
and each reaches what it should (the observation, the motion, the dynamics)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pybullet as p
import pytest

import envs  # noqa: F401  (registers the ids)

RAYS = 24


def _sphere(perturb=None, seed=5, steps=40, actions_seed=0):
    env = gym.make("SphereNav-v0", preset="stage1", perturb=perturb, disable_env_checker=True).unwrapped
    try:
        obs, _ = env.reset(seed=seed)
        observations, positions = [obs], []
        rng = np.random.default_rng(actions_seed)
        for _ in range(steps):
            obs, _, term, trunc, info = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            observations.append(obs)
            positions.append(info["position"])
            if term or trunc:
                break
        return np.array(observations), np.array(positions), env.layout
    finally:
        env.close()


def test_all_off_is_bit_identical_to_no_option():
    a, pa, _ = _sphere(None)
    b, pb, _ = _sphere({"lidar_noise_m": 0.0, "action_delay_steps": 0, "actuation_scale": 1.0})
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(pa, pb)


def test_lidar_noise_perturbs_only_the_lidar_and_keeps_the_scene():
    a, pa, la = _sphere(None)
    b, pb, lb = _sphere({"lidar_noise_m": 0.05})
    assert la.boxes == lb.boxes and la.cylinders == lb.cylinders  # the same episode
    np.testing.assert_array_equal(pa, pb)  # the motion is the same: the agent here is open-loop
    np.testing.assert_array_equal(a[:, RAYS:], b[:, RAYS:])
    diff = b[:, :RAYS] - a[:, :RAYS]
    assert 0.03 < np.std(diff) < 0.07


def test_perturbed_episodes_are_reproducible_and_seed_dependent():
    first, _, _ = _sphere({"lidar_dropout": 0.2, "lidar_noise_m": 0.02})
    again, _, _ = _sphere({"lidar_dropout": 0.2, "lidar_noise_m": 0.02})
    other, _, _ = _sphere({"lidar_dropout": 0.2, "lidar_noise_m": 0.02}, seed=6)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first[:5, :RAYS], other[:5, :RAYS])


def test_action_delay_holds_the_robot_still_for_the_delayed_steps():
    _, still, _ = _sphere({"action_delay_steps": 3}, steps=6)
    _, moving, _ = _sphere(None, steps=6)
    assert np.abs(still[:3] - still[0]).max() < 1e-3  # no force yet
    assert np.abs(moving[2] - moving[0]).max() > 1e-3


def test_actuation_scale_weakens_the_push():
    _, full, _ = _sphere(None, steps=20, actions_seed=1)
    _, weak, _ = _sphere({"actuation_scale": 0.25}, steps=20, actions_seed=1)
    assert np.linalg.norm(weak[-1] - weak[0]) < np.linalg.norm(full[-1] - full[0])


def test_mass_and_friction_are_drawn_per_episode_and_applied():
    env = gym.make("SphereNav-v0", preset="stage1", perturb={"mass_rel": 0.5, "friction_rel": 0.5},
                   disable_env_checker=True).unwrapped
    try:
        nominal_mass, nominal_friction = env.config.robot_mass, env.config.lateral_friction
        masses, frictions = [], []
        for seed in range(6):
            env.reset(seed=seed)
            info = p.getDynamicsInfo(env.robot_body, -1, physicsClientId=env.physics_client_id)
            masses.append(info[0])
            frictions.append(info[1])
        assert len(set(masses)) == 6
        assert all(0.5 * nominal_mass <= m <= 1.5 * nominal_mass for m in masses)
        assert all(0.5 * nominal_friction <= f <= 1.5 * nominal_friction for f in frictions)
        env.reset(seed=3)
        assert p.getDynamicsInfo(env.robot_body, -1, physicsClientId=env.physics_client_id)[0] == masses[3]
    finally:
        env.close()


def test_obstacle_speed_randomisation_moves_the_cylinders_differently():
    def cylinder_path(perturb):
        env = gym.make("SphereNav-v0", preset="stage2", perturb=perturb, disable_env_checker=True).unwrapped
        try:
            env.reset(seed=2)
            out = []
            for _ in range(10):
                env.step(np.zeros(2, dtype=np.float32))
                out.append(env.layout.motion.positions().copy())
            return np.array(out)
        finally:
            env.close()

    nominal, faster = cylinder_path(None), cylinder_path({"obstacle_speed_rel": 0.9})
    assert nominal.shape == faster.shape and not np.allclose(nominal, faster)


def _car(perturb=None, steps=6):
    env = gym.make("CarSearch-v0", perturb=perturb, camera_trigger="always", disable_env_checker=True).unwrapped
    try:
        obs, info = env.reset(seed=3)
        out = [(obs["observation"], obs["views"], info["pose"])]
        for t in range(steps):
            obs, _, term, trunc, info = env.step(t % 3)
            out.append((obs["observation"], obs["views"], info["pose"]))
            if term or trunc:
                break
        return out
    finally:
        env.close()


def test_car_sonar_and_camera_perturbations_reach_the_observation():
    clean = _car()
    noisy = _car({"sonar_noise_m": 0.1, "image_noise": 20.0})
    assert clean[0][0][0] != noisy[0][0][0]  # the ultrasonic reading
    diff = noisy[0][1].astype(float) - clean[0][1].astype(float)
    assert 10.0 < np.std(diff) < 25.0
    np.testing.assert_array_equal(clean[0][2], noisy[0][2])  # the same start


def test_car_command_delay_keeps_the_car_in_place_first():
    delayed = _car({"action_delay_steps": 2})
    assert np.array_equal(delayed[0][2], delayed[2][2]) and not np.array_equal(delayed[2][2], delayed[3][2])


def test_bad_option_is_one_line_from_the_env():
    with pytest.raises(ValueError, match=r"perturb\.lidar_dropout=2 is invalid; allowed"):
        gym.make("SphereNav-v0", preset="stage1", perturb={"lidar_dropout": 2}, disable_env_checker=True)


def test_the_randomisation_preset_reaches_every_curriculum_stage(tmp_path):
    from omegaconf import OmegaConf

    from nrnh_torchrl.spherenav.curriculum import Curriculum, stage_config
    from nrnh_torchrl.spherenav.rehearsal import training_env_config
    from tests.conftest import compose_cfg

    cfg = compose_cfg(["+experiment=curriculum_full", "+perturb=domain_randomisation"])
    plain = OmegaConf.to_container(cfg, resolve=True)
    cur = Curriculum(plain, tmp_path, None).cur
    for stage in cur["order"]:
        assert stage_config(plain, stage)["env"]["params"]["perturb"]["lidar_noise_m"] == 0.05  # the gate's env
        trained = training_env_config(cur, stage)
        members = trained["params"].get("members", [trained["params"]])
        assert all(m["perturb"]["mass_rel"] == 0.3 for m in members)  # rehearsed stages too
    plain = OmegaConf.to_container(compose_cfg(["+experiment=curriculum_full"]), resolve=True)
    assert all("perturb" not in env["params"] for env in Curriculum(plain, tmp_path, None).cur["stages"].values())
