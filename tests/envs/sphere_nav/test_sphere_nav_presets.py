"""The YAML env presets agree with the Python ones, and every preset builds the scene it describes."""

from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from envs import SphereNavEnv
from envs.sphere_nav.presets import INTENDED_REWARD, PRESETS, STAGES, SphereNavConfig, resolve_config

CONF = Path(__file__).resolve().parents[3] / "conf"


def as_yaml(value):
    if isinstance(value, tuple):
        return [as_yaml(v) for v in value]
    return value


def load(name):
    return yaml.safe_load((CONF / "env" / f"spherenav_{name}.yaml").read_text())


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_yaml_matches_python(name):
    cfg = load(name)
    assert (cfg["name"], cfg["id"], cfg["family"]) == (f"spherenav_{name}", "SphereNav-v0", "spherenav")
    assert cfg["intended_reward"] == f"spherenav_{INTENDED_REWARD[name]}"
    params = dict(cfg["params"])
    assert params.pop("preset") == name
    # the YAML lists every preset value, plus a few SphereNavConfig defaults a user is likely to override
    defaults = {f.name: f.default for f in fields(SphereNavConfig)}
    listed_defaults = {k: v for k, v in params.items() if k not in PRESETS[name]}
    assert set(listed_defaults) <= {"lidar_rays", "lidar_range", "frame", "goal_metric", "path_margin", "path_cost"}
    assert listed_defaults == {k: as_yaml(defaults[k]) for k in listed_defaults}
    assert {k: v for k, v in params.items() if k in PRESETS[name]} == {k: as_yaml(v) for k, v in PRESETS[name].items()}
    # Built from the YAML params (lists, as OmegaConf hands them over) == built from the preset name.
    assert resolve_config(name, None, params) == resolve_config(name)


def test_table_5_rows():
    assert [tuple(STAGES[k].values()) for k in range(1, 7)] == [
        (10.0, 2, 1, 0.45, 0.0),
        (20.0, 2, 2, 0.65, 0.0),
        (30.0, 2, 3, 0.85, 0.0),
        (40.0, 3, 3, 1.00, 0.0),
        (50.0, 3, 4, 1.20, 0.0),
        (50.0, 4, 5, 1.40, 0.5),
    ]
    six = resolve_config("stage6")
    assert six.n_orbital == round(0.5 * 5) and six.omega_bounds == pytest.approx((0.25 * 1.4, 0.80 * 1.4))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_resets_and_steps(name):
    env = SphereNavEnv(preset=name)
    obs, _ = env.reset(seed=0)
    cfg = env.config
    assert len(env.layout.boxes) == cfg.n_static and len(env.layout.cylinders) == cfg.n_dynamic
    obs, *_ = env.step(np.array([0.2, -0.3], dtype=np.float32))
    assert env.observation_space.contains(obs)
    env.close()


_ENV = {}


def shared_env():
    if "env" not in _ENV:
        _ENV["env"] = SphereNavEnv(preset="stage6", max_steps=200)
    return _ENV["env"]


@settings(max_examples=15, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    actions=st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=1, max_size=60),
)
def test_in_bounds_actions_keep_observations_finite(seed, actions):
    env = shared_env()
    obs, _ = env.reset(seed=seed)
    assert np.all(np.isfinite(obs))
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(np.array(action, dtype=np.float32))
        assert np.all(np.isfinite(obs)) and np.isfinite(reward)
        assert env.observation_space.contains(obs)
        assert np.all(np.isfinite(info["episode_reward_terms"]))
        if terminated or truncated:
            obs, _ = env.reset()
