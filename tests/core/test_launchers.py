"""Hydra launchers (conf/hydra/launcher): a real two-job sweep through submitit's local executor, the SLURM
launcher's composed settings, and the wandb group that one sweep's runs share."""

from __future__ import annotations

import json
import subprocess
import sys

import torch
from hydra import compose, initialize_config_dir

from nrnh_torchrl.core.run_logger import sweep_group
from tests.conftest import CONF, ROOT, TINY, run_train_subprocess


def _hydra_cfg(overrides: list[str]):
    with initialize_config_dir(version_base="1.3", config_dir=str(CONF)):
        return compose(config_name="train", overrides=overrides, return_hydra_config=True).hydra


def test_slurm_launcher_settings():
    launcher = _hydra_cfg(["hydra/launcher=slurm", "hydra.launcher.partition=cpu", "hydra.launcher.timeout_min=90",
                           "hydra.launcher.mem_gb=16"]).launcher
    assert launcher._target_ == "hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher"
    assert (launcher.partition, launcher.timeout_min, launcher.mem_gb) == ("cpu", 90, 16)
    assert (launcher.cpus_per_task, launcher.gpus_per_node, launcher.max_num_timeout) == (2, 0, 0)
    # without a partition sbatch uses the cluster's default one
    assert _hydra_cfg(["hydra/launcher=slurm"]).launcher.partition is None


def test_local_launcher_settings():
    launcher = _hydra_cfg(["hydra/launcher=local"]).launcher
    assert launcher._target_ == "hydra_plugins.hydra_submitit_launcher.submitit_launcher.LocalLauncher"
    assert launcher.cpus_per_task == 2 and launcher.timeout_min == 1440


def test_no_sweep_group_outside_a_multirun():
    assert sweep_group() is None


def test_two_seed_sweep_on_the_local_launcher_then_aggregate(tmp_path):
    args = ["-m", "seed=1,2", "hydra/launcher=local", "logger=wandb"]
    args += [a for a in TINY if not a.startswith(("logger", "train.total_frames", "train.init_random"))]
    args += ["train.total_frames=100", "train.init_random_frames=50"]
    proc = run_train_subprocess(args, cwd=tmp_path, timeout=400)
    assert proc.returncode == 0, proc.stderr[-3000:]
    sweeps = list((tmp_path / "outputs" / "multirun").glob("*/*"))
    assert len(sweeps) == 1, sweeps
    sweep = sweeps[0]
    runs = sorted(p.parent for p in sweep.glob("*/summary.json"))
    assert [r.name for r in runs] == ["0_spherenav_final_sac_s1", "1_spherenav_final_sac_s2"]
    assert [json.loads((r / "summary.json").read_text())["seed"] for r in runs] == [1, 2]
    assert (sweep / ".submitit").is_dir(), "the jobs did not go through submitit"

    # one wandb group for the sweep: in the config the checkpoints carry, and in each offline wandb run
    group = "_".join(sweep.parts[-2:])
    for run in runs:
        ckpt = sorted((run / "checkpoints").glob("*.pt"))[-1]
        assert torch.load(ckpt, weights_only=False)["config"]["logger"]["group"] == group
        (record,) = run.glob("wandb/offline-run-*/run-*.wandb")
        assert group.encode() in record.read_bytes()

    agg = subprocess.run([sys.executable, "-m", "nrnh_torchrl.evaluation.aggregate", str(sweep)], cwd=tmp_path,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, capture_output=True, text=True,
                         timeout=120)
    assert agg.returncode == 0, agg.stderr[-3000:]
    assert "| 2 |" in agg.stdout  # one setting over 2 seeds
    assert (sweep / "aggregate.md").is_file()
