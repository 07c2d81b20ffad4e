"""Bad-input catalogue: each wrong input stops with one line that names the bad value and what is allowed.

Cases already covered elsewhere are not repeated: Hydra composition in-process (test_config_compose), the
check_config ranges of train.* / eval.* (test_config_compose), SphereNav constructor arguments and actions
(tests/envs/test_sphere_nav_env), CarSearch actions and layouts (test_car_env, test_car_layouts), evaluate.py with
a missing or observation-incompatible checkpoint (test_evaluation_cli), SAC on the car env (test_training).
Config errors leave ``train.py`` with status 2 (``nrnh_torchrl/core/cli.py``); Hydra's own composition errors (unknown
group value, unknown key) exit with Hydra's status 1 and its message, which names the key and lists the options.
"""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest
import torch

from envs.ur3.reach import UR3ReachEnv
from nrnh_torchrl.core.checkpoint import CheckpointManager
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.pipeline import run
from tests.conftest import TINY, compose_cfg, run_train_subprocess

QUIET = [a for a in TINY if not a.startswith("logger")] + ["logger=none"]
NO_STEPS = [a for a in QUIET if not a.startswith("env.params.max_steps")]
# the discrete car as a plain training run (its default job is the tri-fold pipeline)
CAR_DQN = NO_STEPS + ["env=car_static_a", "algo=dqn", "job=train"]
BAD_YAML = "name: broken\nblocks: [1, 2\n"

# (id, overrides, message fragment). Every one is a ConfigError raised by pipeline.run before any training.
CONFIG_CASES = [
    ("negative_lr", QUIET + ["algo.actor_lr=-1"], "algo.actor_lr=-1 is invalid; expected a number > 0.0"),
    ("zero_policy_delay", QUIET + ["algo=td3", "algo.policy_delay=0"], "algo.policy_delay=0 is invalid"),
    ("empty_hidden", QUIET + ["algo.hidden_sizes=[]"], "algo.hidden_sizes=[] is invalid; expected a non-empty list"),
    ("zero_width_hidden", QUIET + ["algo.hidden_sizes=[32,0]"], "algo.hidden_sizes=[32, 0] is invalid"),
    ("layer_norm_not_bool", QUIET + ["++algo.critic_layer_norm=yes"],
     "algo.critic_layer_norm='yes' is invalid; allowed: true, false"),
    ("string_utd", QUIET + ["train.utd_ratio=fast"], "train.utd_ratio='fast' is invalid; expected a number > 0.0"),
    ("gpu_device", QUIET + ["device=cuda"], "device='cuda'"),
    ("unknown_device", QUIET + ["device=tpu"], "device='tpu' is invalid; allowed: cpu, cuda, cuda:<index> or auto"),
    ("unknown_collector", QUIET + ["train.collector=ray"],
     "train.collector='ray' is not known; allowed: sync, async, multi_sync, multi_async"),
    ("collector_workers_zero", QUIET + ["train.collector=multi_async", "train.collector_workers=0"],
     "train.collector_workers=0 is invalid; expected an integer >= 1"),
    ("exact_resume_not_bool", QUIET + ["++train.exact_resume=maybe"], "train.exact_resume='maybe' is invalid"),
    ("exact_resume_without_replay", QUIET + ["++train.exact_resume=true"],
     "train.exact_resume=true needs train.save_replay_buffer=true"),
    ("unknown_backend", QUIET + ["logger.backend=mlflow"], "logger.backend='mlflow' is not known; allowed: wandb"),
    ("seed_past_64_bits", QUIET + [f"seed={2**64}"],
     "seed=18446744073709551616 is invalid; expected an integer in [0, 2**63)"),
    ("obs_norm_decay_above_one", QUIET + ["obs_norm.decay=2"],
     "obs_norm.decay=2 is invalid; expected a number in (0, 1]"),
    ("obs_norm_decay_zero", QUIET + ["obs_norm.decay=0"], "obs_norm.decay=0 is invalid"),
    ("buffer_below_batch", QUIET + ["algo.buffer_size=16", "algo.batch_size=32"],
     "algo.buffer_size=16 is below algo.batch_size=32; expected buffer_size >= batch_size"),
    # env parameters reach the simulator's own validation and come back naming the env
    ("unknown_env_param", QUIET + ["+env.params.n_rays=0"],
     "env='spherenav_final' (env.params / reward.terms): unknown SphereNav argument(s) ['n_rays']; allowed: preset"),
    ("zero_rays", QUIET + ["env.params.lidar_rays=0"], "lidar_rays=0 is invalid; allowed: an integer >= 1"),
    ("negative_obstacles", QUIET + ["env.params.n_static=-1"], "n_static=-1 is invalid; allowed: an integer >= 0"),
    ("string_obstacles", QUIET + ["env.params.n_dynamic=many"], "n_dynamic='many' is invalid"),
    ("zero_arena", QUIET + ["env.params.arena_size=0"], "arena_size=0 is invalid; allowed: a number > 0.0"),
    ("zero_max_steps", NO_STEPS + ["env.params.max_steps=0"], "max_steps=0 is invalid; allowed: an integer >= 1"),
    ("goal_outside", QUIET + ["env.params.goal=[9.0,1.0]"], "inside the arena"),
    ("negative_curriculum_budget", ["pipeline=curriculum", "curriculum.budget_scale=-1"] + QUIET,
     "curriculum.budget_scale=-1.0 is invalid; expected a number > 0"),
    # algorithm against action space
    ("sac_on_ur3", NO_STEPS + ["env=ur3_reach", "algo=sac"],
     "algo='sac' cannot drive a discrete action space; it supports: continuous"),
    # a plain training run (job=train) of the discrete car; on the car's default tri-fold job algo=td3 is TD3-m
    ("td3_on_car", NO_STEPS + ["env=car_static_a", "algo=td3", "job=train"],
     "algo='td3' cannot drive a discrete action space"),
    ("dqn_on_spherenav", QUIET + ["algo=dqn", "algo.hidden_sizes=[32,32]"],
     "algo='dqn' cannot drive a continuous action space; it supports: discrete"),
    ("car_layout_unknown_field", CAR_DQN + ["env.params.layout={tmp}/extra.yaml"],
     "field 'size' is not known; allowed: name, arena_size"),
    ("car_layout_unparsable", CAR_DQN + ["env.params.layout={tmp}/broken.yaml"],
     "broken.yaml: cannot be parsed (while parsing a flow sequence"),
    ("car_layout_missing", CAR_DQN + ["env.params.layout={tmp}/none.yaml"],
     "none.yaml does not exist"),
    # failed-scene replay of training envs
    ("scene_replay_prob", QUIET + ["train.failed_scene_replay.prob=1.5"],
     "train.failed_scene_replay.prob=1.5 is invalid; allowed: a number in [0, 1]"),
    ("scene_replay_unknown_key", QUIET + ["+train.failed_scene_replay.weight=2"],
     "train.failed_scene_replay has unknown keys ['weight']; allowed: ['prob', 'max_replays', 'capacity']"),
    ("scene_replay_on_ur3", NO_STEPS + ["env=ur3_reach", "algo=dqn", "train.failed_scene_replay.prob=0.5"],
     "train.failed_scene_replay.prob=0.5 applies to off-policy training on SphereNav envs; algo.kind='offpolicy' "
     "on env family 'ur3' does not read it"),
    ("scene_replay_tabular", ["env=ur3_reach", "logger=none", "train.failed_scene_replay.prob=0.5"],
     "algo.kind='tabular' on env family 'ur3' does not read it: allowed here: prob=0"),
    ("scene_replay_car", CAR_DQN + ["train.failed_scene_replay.prob=0.5"], "on env family 'car' does not read it"),
]


def _layouts(tmp_path) -> None:
    (tmp_path / "extra.yaml").write_text("name: x\nblocks: []\nsize: 3\n")
    (tmp_path / "broken.yaml").write_text(BAD_YAML)


@pytest.mark.parametrize("overrides,message", [c[1:] for c in CONFIG_CASES], ids=[c[0] for c in CONFIG_CASES])
def test_config_error_is_one_line(overrides, message, tmp_path):
    _layouts(tmp_path)
    from nrnh_torchrl.jobs import job_name, run_job

    cfg = compose_cfg([o.replace("{tmp}", str(tmp_path)) for o in overrides])
    with pytest.raises(ConfigError) as info:
        run_job(cfg) if job_name(cfg) != "train" else run(cfg, run_dir=tmp_path / "run")
    text = str(info.value)
    assert message in text, text
    assert "\n" not in text
    assert not (tmp_path / "run" / "checkpoints").exists()


@pytest.mark.parametrize(
    "action",
    [float("nan"), math.inf, 6, -1, 2.5, np.array([0, 1])],
    ids=["nan", "inf", "too_big", "negative", "fractional", "vector"],
)
def test_ur3_refuses_bad_actions(action):
    env = UR3ReachEnv()
    try:
        env.reset(seed=0)
        with pytest.raises(ValueError, match=r"action=.* is invalid; allowed: an integer in 0..5"):
            env.step(action)
    finally:
        env.close()


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """A finished tiny run with checkpoints at 100 and 200 frames."""
    run_dir = tmp_path_factory.mktemp("trained")
    run(compose_cfg(QUIET + ["train.total_frames=200"]), run_dir=run_dir)
    return run_dir


def test_resume_with_a_network_that_does_not_fit_names_the_checkpoint(trained, tmp_path):
    """A checkpoint whose weights do not fit its own config (hidden sizes edited) is refused in one line."""
    path = CheckpointManager(trained).list()[-1]
    state = torch.load(path, weights_only=False)
    state["config"]["algo"]["hidden_sizes"] = [16, 16]
    bad = tmp_path / "ckpt_0000000200.pt"
    torch.save(state, bad)
    with pytest.raises(CheckpointError) as info:
        run(compose_cfg([f"resume={bad}"]))
    text = str(info.value)
    assert text.startswith(f"checkpoint {bad} does not match this config: ")
    assert "torch.Size([32, 31]) does not fit the entry of shape torch.Size([16, 31])" in text and "\n" not in text


def test_resume_with_a_checkpoint_of_another_env_is_refused(trained, tmp_path):
    """Weights trained on one observation size cannot drive an env with another."""
    path = CheckpointManager(trained).list()[-1]
    state = torch.load(path, weights_only=False)
    state["config"]["env"]["params"]["lidar_rays"] = 12  # 31 -> 19 observation dims
    bad = tmp_path / "ckpt_0000000200.pt"
    torch.save(state, bad)
    with pytest.raises(CheckpointError, match=f"checkpoint {bad} does not match this config: .*does not fit"):
        run(compose_cfg([f"resume={bad}"]))


def test_every_checkpoint_broken_is_one_clear_error(trained, tmp_path):
    for src in CheckpointManager(trained).list():
        (tmp_path / "checkpoints").mkdir(exist_ok=True)
        (tmp_path / "checkpoints" / src.name).write_bytes(src.read_bytes()[: 100])
    with pytest.raises(CheckpointError, match="no loadable checkpoint .* every checkpoint is broken"):
        run(compose_cfg([f"resume={tmp_path}"]))


# (id, train.py arguments, exit status, last stderr line must contain). {tmp} is the test's folder.
CLI_CASES = [
    ("unknown_env_param", QUIET + ["+env.params.n_rays=0"], 2,
     "error: env='spherenav_final' (env.params / reward.terms): unknown SphereNav argument(s) ['n_rays']"),
    ("sac_on_ur3", NO_STEPS + ["env=ur3_reach", "algo=sac"], 2,
     "error: algo='sac' cannot drive a discrete action space; it supports: continuous"),
    ("layout_unparsable", CAR_DQN + ["env.params.layout={tmp}/broken.yaml"], 2,
     "broken.yaml: cannot be parsed (while parsing a flow sequence"),
    ("resume_truncated_file", ["resume={tmp}/ckpt_0000000100.pt"], 2,
     "error: checkpoint {tmp}/ckpt_0000000100.pt is truncated or corrupt"),
    ("resume_missing", ["resume={tmp}/nowhere"], 2, "error: resume={tmp}/nowhere: no such run folder or checkpoint"),
    # Hydra's own errors: status 1, its message names the key / lists the options (last line is its hint)
    ("unknown_group_value", ["algo=nope"], 1, "Could not find 'algo/nope'"),
    ("unknown_key", ["train.total_framez=10"], 1, "Key 'total_framez' is not in struct"),
    ("param_not_in_env_config", ["env.params.n_rays=0"], 1, "Key 'n_rays' is not in struct"),
]


@pytest.mark.parametrize("args,status,expected", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_train_py_exit_status_and_message(args, status, expected, trained, tmp_path):
    _layouts(tmp_path)
    truncated = tmp_path / "ckpt_0000000100.pt"
    truncated.write_bytes(CheckpointManager(trained).list()[0].read_bytes()[:2000])
    args = [a.replace("{tmp}", str(tmp_path)) for a in args] + [f"hydra.run.dir={tmp_path / 'run'}"]
    proc = run_train_subprocess(args, cwd=tmp_path, timeout=120)
    assert proc.returncode == status, proc.stderr[-2000:]
    expected = expected.replace("{tmp}", str(tmp_path))
    if status == 2:
        assert expected in proc.stderr.strip().splitlines()[-1], proc.stderr[-2000:]
        assert "Traceback" not in proc.stderr
    else:
        assert expected in proc.stderr, proc.stderr[-2000:]


def test_multi_line_load_errors_are_folded_into_one_line(tmp_path):
    """torch's load_state_dict lists every mismatched tensor on its own line; the user gets one line."""
    from nrnh_torchrl.core.checkpoint import restore_or_raise

    def load(state: dict) -> None:
        raise RuntimeError("Error(s) in loading state_dict for MLP:\n\tsize mismatch for 0.weight: [32, 31] vs [16, 31]"
                           "\n\tsize mismatch for 0.bias\n\tsize mismatch for 2.weight\n\tsize mismatch for 2.bias")

    with pytest.raises(CheckpointError) as info:
        restore_or_raise(load, {"path": tmp_path / "ckpt.pt", "state": {}})
    assert str(info.value) == (f"checkpoint {tmp_path / 'ckpt.pt'} does not match this config: Error(s) in loading "
                               "state_dict for MLP:; size mismatch for 0.weight: [32, 31] vs [16, 31]; size mismatch "
                               "for 0.bias (+2 more)")


def test_a_run_folder_belongs_to_one_run(trained, tmp_path):
    """A fresh run into a finished run's folder, or a resume from one of its older checkpoints, is refused."""
    folder = tmp_path / "finished"
    shutil.copytree(trained, folder)
    with pytest.raises(ConfigError, match=r"already holds a run \(checkpoints/ckpt_.*\): continue it with resume="):
        run(compose_cfg(QUIET + ["seed=2"]), run_dir=folder)
    checkpoints = sorted((folder / "checkpoints").glob("ckpt_*.pt"))
    assert len(checkpoints) >= 2
    with pytest.raises(CheckpointError, match=f"is older than {checkpoints[-1].name} of the same run"):
        run(compose_cfg(QUIET + [f"resume={checkpoints[0]}"]))
    assert sorted((folder / "checkpoints").glob("ckpt_*.pt")) == checkpoints  # nothing was touched


def test_train_py_refuses_an_occupied_run_folder_before_hydra_writes_into_it(trained, tmp_path):
    folder = tmp_path / "finished"
    shutil.copytree(trained, folder)
    (folder / ".hydra").mkdir(exist_ok=True)
    (folder / ".hydra" / "config.yaml").write_text("the finished run's config\n")
    proc = run_train_subprocess([*QUIET, "seed=2", f"hydra.run.dir={folder}"], cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "already holds a run" in proc.stderr and f"resume={folder}" in proc.stderr
    assert (folder / ".hydra" / "config.yaml").read_text() == "the finished run's config\n"


def test_a_refused_config_leaves_no_run_folder(tmp_path):
    proc = run_train_subprocess([*QUIET, "train.total_frames=-1"], cwd=tmp_path)
    assert proc.returncode == 2 and "train.total_frames=-1 is invalid" in proc.stderr
    assert not list((tmp_path / "outputs").glob("*/*")), list((tmp_path / "outputs").rglob("*"))


def test_two_processes_never_write_one_run_folder(trained, tmp_path):
    """A second process on a folder in use (here: this test holds its lock) is refused; the lock dies with its
    holder, so nothing stale is left once it is released."""
    import fcntl

    folder = tmp_path / "busy"
    shutil.copytree(trained, folder)
    with open(folder / ".lock", "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        fh.write("process 12345\n")
        fh.flush()
        proc = run_train_subprocess([f"resume={folder}", "train.total_frames=300"], cwd=tmp_path)
        assert proc.returncode == 2, proc.stderr[-2000:]
        assert f"run folder {folder} is in use by process 12345" in proc.stderr
    from nrnh_torchrl.core.run_logger import run_lock

    with run_lock(folder):  # released: the next process takes it
        assert "process" in (folder / ".lock").read_text()


def test_an_empty_resume_is_refused_rather_than_starting_a_fresh_run(tmp_path):
    from nrnh_torchrl.jobs import run_job

    with pytest.raises(ConfigError, match="resume= is empty; expected a run folder or a checkpoint file"):
        run_job(compose_cfg([*QUIET, "resume="]))


def test_resume_without_a_run_dir_logs_into_the_run_folder_and_makes_no_second_one(trained, tmp_path):
    folder = tmp_path / "killed"
    shutil.copytree(trained, folder)
    (folder / ".hydra").mkdir(exist_ok=True)
    (folder / ".hydra" / "config.yaml").write_text("the run's own config\n")
    last = sorted((folder / "checkpoints").glob("ckpt_*.pt"))[-1]
    last.unlink()  # as if killed before its last checkpoint
    last.with_name(last.name + ".sha256").unlink()
    (folder / "summary.json").unlink()
    proc = run_train_subprocess([f"resume={folder}"], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert not (tmp_path / "outputs").exists()  # no dated folder for the resumed process
    assert (folder / ".hydra" / "config.yaml").read_text() == "the run's own config\n"
    assert "resuming" in (folder / "train.log").read_text()
    assert json.loads((folder / "summary.json").read_text())["frames"] == 200
    # a run killed before its first checkpoint holds only Hydra's files: its refused resume must not remove it
    early = tmp_path / "early"
    (early / ".hydra").mkdir(parents=True)
    (early / "train.log").write_text("the first minutes of a run\n")
    refused = run_train_subprocess([f"resume={early}"], cwd=tmp_path)
    assert refused.returncode == 2 and "no loadable checkpoint" in refused.stderr
    assert (early / "train.log").read_text().startswith("the first minutes of a run")


@pytest.mark.skipif(torch.cuda.is_available(), reason="the message for a machine without a visible GPU")
def test_cuda_without_a_gpu_says_so_and_how_to_run_on_the_cpu(tmp_path):
    with pytest.raises(ConfigError, match=r"device='cuda': torch sees no CUDA GPU on this machine \(torch.cuda."
                                          r"is_available\(\) is false\); run on the CPU with device=cpu"):
        run(compose_cfg(QUIET + ["device=cuda"]), run_dir=tmp_path)
