"""Failed-scene replay: a failed episode's layout and start come back exactly, successes never, the default
stream is untouched, and bad settings name themselves."""

import gymnasium as gym
import numpy as np
import pytest

import envs  # noqa: F401  (registers the ids)
from envs.sim.scene_replay import SceneReplay


def draws(replay: SceneReplay | None, outcomes: list[bool], seed: int = 5) -> list[int]:
    """One 'scene' (an integer drawn from the generator) per episode, each ending with the given outcome."""
    rng = np.random.default_rng(seed)

    def scene() -> int:
        return int(rng.integers(1 << 40))

    out = []
    for success in outcomes:
        out.append(scene() if replay is None else replay.draw(rng, scene))
        if replay is not None:
            replay.episode_end(success)
    return out


def test_a_failed_scene_is_replayed_until_max_replays_then_the_stream_goes_on():
    replay = SceneReplay(prob=1.0, max_replays=2, capacity=8)
    a, b, c, d = draws(replay, [False, False, False, True])
    assert a == b == c  # the failure and its two replays
    assert d != a
    assert replay.replayed == 2 and len(replay) == 0


def test_solved_scenes_are_not_queued_and_prob_zero_leaves_the_stream_untouched():
    plain = draws(None, [False] * 6)
    assert draws(SceneReplay(prob=0.0, max_replays=3, capacity=8), [False] * 6) == plain
    replay = SceneReplay(prob=1.0, max_replays=3, capacity=8)
    assert draws(replay, [True] * 6) == plain  # nothing failed: nothing queued, no coin tossed
    assert replay.replayed == 0


def test_a_full_queue_drops_its_oldest_scene():
    replay = SceneReplay(prob=0.0, max_replays=1, capacity=2)
    first, *_ = draws(replay, [False, False, False])
    replay.prob = 1.0
    rng = np.random.default_rng(0)
    replayed = [replay.draw(rng, lambda: int(rng.integers(1 << 40))) for _ in range(2)]
    assert first not in replayed and len(set(replayed)) == 2


def test_state_dict_round_trip_replays_the_same_scenes():
    replay = SceneReplay(prob=0.5, max_replays=3, capacity=8)
    draws(replay, [False, True, False, False])
    clone = SceneReplay(prob=0.5, max_replays=3, capacity=8)
    clone.load_state_dict(replay.state_dict())
    assert draws(clone, [False] * 5, seed=9) == draws(replay, [False] * 5, seed=9)


@pytest.mark.parametrize("key, value", [("prob", 1.5), ("prob", -0.1), ("max_replays", 0), ("capacity", 2.5)])
def test_bad_settings_name_the_value(key, value):
    settings = {"prob": 0.5, "max_replays": 2, "capacity": 8} | {key: value}
    with pytest.raises(ValueError, match=rf"failed_scene_replay\.{key}={value!r} is invalid; allowed"):
        SceneReplay(**settings)


def _scene(env) -> tuple:
    layout = env.layout
    boxes = tuple((tuple(b.center), tuple(b.half_extents)) for b in layout.boxes)
    return boxes, tuple(np.round(env.unwrapped._position, 9))


def test_the_env_replays_a_failed_episodes_layout_and_start():
    env = gym.make("SphereNav-v0", preset="stage3", max_steps=3).unwrapped  # boxes and moving cylinders
    env.enable_scene_replay(prob=1.0, max_replays=1, capacity=4)
    scenes, first_obs = [], []
    for i in range(3):
        obs, _ = env.reset(seed=21) if i == 0 else env.reset()
        scenes.append(_scene(env))
        first_obs.append(obs)
        done = False
        while not done:  # standing still until the 3-step time limit: a failure
            _, _, terminated, truncated, info = env.step(np.zeros(2))
            done = terminated or truncated
        assert not info["success"]
    env.close()
    assert scenes[0] == scenes[1] and scenes[2] != scenes[0]
    np.testing.assert_array_equal(first_obs[0], first_obs[1])  # same lidar, goal and cylinders at the start


def test_an_env_without_it_never_replays():
    env = gym.make("SphereNav-v0", preset="stage3", max_steps=3).unwrapped
    assert env.scene_replay is None
    env.close()


def test_the_collection_process_env_replays_too():
    """A process collector (train.collector=async) builds its env in another process from a pickled factory: it
    must replay as well."""
    import pickle
    from functools import partial

    from omegaconf import OmegaConf

    from nrnh_torchrl.core.envs import gym_unwrapped, make_env
    from nrnh_torchrl.core.scene_replay import replaying_env, scene_replay_settings
    from tests.conftest import CONF

    cfg = OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml"))
    settings = scene_replay_settings({"failed_scene_replay": {"prob": 0.4, "max_replays": 2, "capacity": 16}})
    assert scene_replay_settings({"failed_scene_replay": {"prob": 0.0, "max_replays": 2, "capacity": 16}}) is None
    factory = pickle.loads(pickle.dumps(partial(replaying_env, partial(make_env, cfg, None, 3, None), settings)))
    env = factory()
    replay = gym_unwrapped(env).scene_replay
    assert (replay.prob, replay.max_replays, replay.capacity) == (0.4, 2, 16)
    env.close()
