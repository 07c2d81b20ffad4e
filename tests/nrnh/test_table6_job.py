"""The Table-6 job's config checks: methods to run and extra envs."""

import pytest
from omegaconf import OmegaConf

from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.nrnh.table6 import _check, run_overrides
from tests.conftest import CONF


def _job() -> dict:
    return OmegaConf.to_container(OmegaConf.load(CONF / "experiment" / "nrnh_table6.yaml"))["nrnh_table6"]


def test_run_methods_must_name_methods_and_extra_envs_may_be_null():
    job = _job()
    job["run_methods"], job["extra_envs"] = ["NRNH-AR"], None
    _check(job)
    job["run_methods"] = ["NRNH"]
    with pytest.raises(ConfigError, match=r"run_methods names unknown methods \['NRNH'\]; allowed: \['DQN'"):
        _check(job)


def test_a_methods_own_overrides_reach_its_command(tmp_path):
    args = run_overrides(_job(), "NRNH-AR-eq12", "car_static_a", 2, tmp_path, None, "none")
    assert "algo.imitation_weight=0.0" in args and "seed=2" in args
    assert "pipeline.perception.cnn2_in_loop=false" in args
