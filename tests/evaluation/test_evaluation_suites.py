"""The suite configs reproduce thesis Tables 7 and 8 and the warm-up mapping; seeds are disjoint and distinct."""

import pytest

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import wilson_interval
from nrnh_torchrl.evaluation.suites import EVAL_SEED_BASE, configuration_seed, expand_suite
from tests.conftest import compose_cfg

# Table 7: id -> (axis, static, dynamic, arena, speed, orbital fraction)
TABLE_7 = {
    "ZS-D1": ("Density", 5, 4, 50, 1.20, 0.0),
    "ZS-D2": ("Density", 3, 7, 50, 1.20, 0.0),
    "ZS-D3": ("Density", 5, 6, 50, 1.20, 0.0),
    "ZS-S1": ("Speed", 3, 4, 50, 1.50, 0.0),
    "ZS-S2": ("Speed", 3, 4, 50, 2.00, 0.0),
    "ZS-A1": ("Arena", 2, 2, 15, 0.85, 0.0),
    "ZS-A2": ("Arena", 4, 5, 70, 1.20, 0.0),
    "ZS-M1": ("Motion", 3, 4, 50, 1.20, 1.0),
    "ZS-M2": ("Motion", 3, 4, 50, 1.20, 0.5),
    "ZS-H1": ("Combined", 5, 6, 50, 1.60, 0.0),
    "ZS-H2": ("Combined", 6, 8, 50, 2.00, 0.0),
}
# Table 8: axis -> (env param, sweep values); the rest fixed at 3 static, 4 dynamic, 50 m, speed 1.20, orbital 0
TABLE_8 = {
    "dynamic_obstacles": ("n_dynamic", [3, 5, 7, 9, 12]),
    "static_obstacles": ("n_static", [3, 5, 7, 10]),
    "dynamic_speed": ("dynamic_speed_scale", [1.20, 1.50, 1.80, 2.20, 3.00]),
    "arena_size": ("arena_size", [10, 25, 50, 70, 100]),
    "orbital_fraction": ("orbital_fraction", [0.0, 0.25, 0.50, 0.75, 1.00]),
}
FIXED = {"n_static": 3, "n_dynamic": 4, "arena_size": 50, "dynamic_speed_scale": 1.20, "orbital_fraction": 0.0}
KEYS = ("n_static", "n_dynamic", "arena_size", "dynamic_speed_scale", "orbital_fraction")


def suite(name, *overrides, **kw):
    cfg = compose_cfg([f"suite={name}", *overrides], config_name="evaluate")
    return expand_suite(cfg.suite, cfg.seed, **kw)


def test_zero_shot_is_table_7_on_the_stage5_env():
    s = suite("zero_shot")
    assert s.episodes == 100 and s.kind == "evaluate"
    assert [e.id for e in s.entries] == list(TABLE_7)
    for e in s.entries:
        axis, *values = TABLE_7[e.id]
        assert e.axis == axis
        assert tuple(e.env["params"][k] for k in KEYS) == pytest.approx(tuple(values))
        # everything else is the Stage-5 env
        assert e.env["params"]["preset"] == "stage5" and e.env["params"]["max_steps"] == 1800
        assert e.env["id"] == "SphereNav-v0"


def test_stress_sweep_is_table_8():
    s = suite("stress_sweep")
    assert s.episodes == 50 and len(s.entries) == 24
    by_axis = {}
    for e in s.entries:
        by_axis.setdefault(e.axis, []).append(e)
    assert set(by_axis) == set(TABLE_8)
    for axis, (param, values) in TABLE_8.items():
        entries = by_axis[axis]
        assert [e.value for e in entries] == pytest.approx(values)
        for e, v in zip(entries, values, strict=True):
            expected = {**FIXED, param: v}
            assert {k: e.env["params"][k] for k in KEYS} == pytest.approx(expected)
    ids = [e.id for e in s.entries]
    assert len(set(ids)) == 24
    assert {"ST-DYN-3", "ST-DYN-12", "ST-SPD-1.20", "ST-SPD-3.00", "ST-STA-10", "ST-SZ-10", "ST-SZ-100"} <= set(ids)


def test_warm_up_maps_to_zero_shot_configurations_and_seeds():
    zs = {e.id: e for e in suite("zero_shot").entries}
    wu = suite("warm_up")
    assert wu.kind == "warm_up" and wu.episodes == 100 and wu.settings["gradient_steps"] == 10_000
    assert wu.settings["replay_start"] == "empty"
    pairs = {"WU-D": "ZS-D2", "WU-S": "ZS-S2", "WU-H": "ZS-H1"}
    assert [e.id for e in wu.entries] == list(pairs)
    for e in wu.entries:
        src = zs[pairs[e.id]]
        assert e.source == src.id and e.env["params"] == src.env["params"]
        assert e.seed == src.seed  # "before" = the zero-shot episodes
        assert len({e.seed, e.after_seed, e.train_seed}) == 3  # fresh seeds after, separate training seeds


def test_seeds_are_distinct_and_above_training_seeds():
    seeds = [e.seed for name in ("zero_shot", "stress_sweep") for e in suite(name).entries]
    assert len(set(seeds)) == len(seeds) == 35
    assert min(seeds) >= EVAL_SEED_BASE
    # training seeds: run seed, + stage strides, + eval.seed_offset (1000003); far below
    assert max(99, 3 + 1_000_003 + 6 * 7919) < min(seeds)
    assert configuration_seed(99, 0, 0) != configuration_seed(98, 0, 0)
    with pytest.raises(ConfigError, match="seed=-1 is invalid"):
        configuration_seed(-1, 0, 0)


def test_thesis_table_16_intervals_are_wilson_at_n_200():
    s = suite("zero_shot")
    for e in s.entries:
        t = e.thesis
        assert t["n"] == 200
        lo, hi = wilson_interval(round(t["success_rate"] * 200), 200)
        assert (lo, hi) == pytest.approx(tuple(t["success_ci"]), abs=6e-4), e.id


def test_only_and_env_params_and_bad_values():
    s = suite("zero_shot", only=["ZS-A1", "ZS-M1"], env_params={"max_steps": 30}, episodes=3)
    assert [e.id for e in s.entries] == ["ZS-A1", "ZS-M1"] and s.episodes == 3
    assert all(e.env["params"]["max_steps"] == 30 for e in s.entries)
    with pytest.raises(ConfigError, match="ZS-X9 not in suite 'zero_shot'; allowed: ZS-D1"):
        suite("zero_shot", only=["ZS-X9"])
    with pytest.raises(ConfigError, match="episodes=0 is invalid"):
        suite("zero_shot", episodes=0)
    with pytest.raises(ConfigError, match="suite.kind='bogus'.*allowed: evaluate, warm_up"):
        suite("zero_shot", "suite.kind=bogus")
    with pytest.raises(ConfigError, match="suite.replay_start='full' is invalid; allowed: empty, filled"):
        suite("warm_up", "suite.replay_start=full")


def test_unseen_scenes_of_table_13_build_valid_envs():
    import gymnasium as gym

    import envs  # noqa: F401

    s = suite("unseen")
    assert [e.id for e in s.entries] == ["UA", "UB", "UC", "UD"]
    base = {e.id: e.env["params"] for e in s.entries}
    assert base["UA"]["n_static"] == 4 and base["UB"]["arena_size"] == 15.0 and base["UC"]["n_dynamic"] == 2
    assert base["UD"]["layout_seed"] != base["UA"]["layout_seed"]
    layouts = {}
    for e in s.entries:
        env = gym.make(e.env["id"], **e.env["params"]).unwrapped
        env.reset(seed=1)
        layouts[e.id] = [tuple(b.center) for b in env.layout.boxes]
        env.close()
    trained = gym.make("SphereNav-v0", preset="controlled_static").unwrapped
    trained.reset(seed=1)
    assert len(layouts["UA"]) == 4 and len(layouts["UC"]) == 0 and len(layouts["UD"]) == 2
    assert layouts["UD"] != [tuple(b.center) for b in trained.layout.boxes]  # UD: the boxes moved
    trained.close()


def test_curriculum_stages_suite_is_table_5_and_each_stage_env():
    from envs.sphere_nav.presets import STAGES

    s = suite("curriculum_stages")
    assert [e.id for e in s.entries] == [f"ST{k}" for k in STAGES] and s.episodes == 100
    for k, e in zip(STAGES, s.entries, strict=True):
        assert {key: e.env["params"][key] for key in KEYS} == pytest.approx(STAGES[k])
        # apart from the preset's name, the same env as training on that stage (env=spherenav_stage<k>)
        stage_env = compose_cfg([f"env=spherenav_stage{k}"]).env.params
        assert {**e.env["params"], "preset": None} == {**stage_env, "preset": None}
        assert e.thesis["n"] == 100
    names = ("zero_shot", "stress_sweep", "unseen", "curriculum_stages")
    seeds = [e.seed for name in names for e in suite(name).entries]
    assert len(set(seeds)) == len(seeds)
