"""Shared helpers: compose the real Hydra config with overrides, and run tiny trainings in-process."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"

# A training run small enough for a unit test: tiny nets, short episodes, few evaluation episodes.
TINY = [
    # the default env is the NRNH-AR car (tri-fold pipeline); these tiny runs train SAC on SphereNav
    "env=spherenav_final",
    "logger=csv",
    "train.total_frames=300",
    "train.frames_per_batch=50",
    "train.init_random_frames=100",
    "train.checkpoint_every_frames=100",
    "train.progress_bar=false",
    "eval.episodes=2",
    "eval.every_frames=150",
    "algo.hidden_sizes=[32,32]",
    "algo.buffer_size=5000",
    "algo.batch_size=32",
    "env.params.max_steps=60",
]


def compose_cfg(overrides: list[str], config_name: str = "train") -> DictConfig:
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        return compose(config_name=config_name, overrides=overrides)


def run_train_subprocess(args: list[str], cwd: Path, timeout: int = 300) -> subprocess.CompletedProcess:
    """Run ``train.py`` as a user would; Hydra writes its run folder under ``cwd/outputs``."""
    return run_script_subprocess("train.py", args, cwd, timeout)


def run_script_subprocess(script: str, args: list[str], cwd: Path, timeout: int = 300) -> subprocess.CompletedProcess:
    """Run a repository script (``train.py``, ``evaluate.py``) as a user would, from ``cwd``."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), WANDB_MODE="offline")
    return subprocess.run(
        [sys.executable, str(ROOT / script), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture
def tiny() -> list[str]:
    return list(TINY)


@pytest.fixture(scope="module")
def stage1_env():
    """The curriculum stage-1 SphereNav env as the algorithms see it, for tests that build losses on its specs."""
    from omegaconf import OmegaConf

    from nrnh_torchrl.core.envs import make_env

    env = make_env(OmegaConf.to_container(OmegaConf.load(CONF / "env" / "spherenav_stage1.yaml")), None, 0, None)
    yield env
    env.close()
