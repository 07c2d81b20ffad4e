"""train.lr_schedule: every optimiser's rate follows the schedule over the frames, and a resumed run gets it back."""

import math

import pytest
import torch

from nrnh_torchrl.core.checkpoint import CheckpointManager, load_checkpoint
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.core.lr_schedule import LRSchedule, lr_factor
from nrnh_torchrl.core.pipeline import run
from tests.conftest import compose_cfg


@pytest.mark.parametrize("kind", ["linear", "cosine"])
def test_factor_runs_from_one_to_the_final_fraction(kind):
    values = [lr_factor(kind, t / 10, 0.25) for t in range(-2, 13)]
    assert values[0] == values[2] == 1.0 and values[-1] == values[-3] == pytest.approx(0.25)  # clamped outside [0, 1]
    assert all(a >= b for a, b in zip(values, values[1:], strict=False)) and values[2] > values[7] > values[12]
    mid = 0.25 + 0.75 * (0.5 if kind == "linear" else 0.5 * (1 + math.cos(math.pi * 0.5)))
    assert lr_factor(kind, 0.5, 0.25) == pytest.approx(mid)
    assert lr_factor("constant", 0.9, 0.25) == 1.0


def _lrs(ckpt_path) -> dict[str, float]:
    state = load_checkpoint(ckpt_path)
    return {name: opt["param_groups"][0]["lr"] for name, opt in state["learner"]["optimizers"].items()}


def test_linear_schedule_in_a_run_and_after_resume(tiny, tmp_path):
    over = tiny + ["algo=sac", "train.lr_schedule=linear", "train.lr_final_fraction=0.2"]
    run(compose_cfg(over), run_dir=tmp_path)
    mgr = CheckpointManager(tmp_path)
    base = 3.0e-4  # conf/algo/sac.yaml's actor, critic and alpha rates
    # updates from 100 to 300 frames: the rate set before the updates of the batch that ends at f frames
    for frames, factor in ((100, 1.0), (200, 0.6), (300, 0.2)):
        lrs = _lrs(mgr.path_for(frames))
        assert set(lrs) == {"actor", "critic", "alpha"}
        assert all(v == pytest.approx(base * factor) for v in lrs.values()), (frames, lrs)
    final = {k: v.clone() for k, v in load_checkpoint(mgr.path_for(300))["learner"]["loss"].items()}
    # a run killed after its 200-frame checkpoint resumes onto the same rates (a pure function of the frames)
    mgr.path_for(300).unlink()
    (tmp_path / "summary.json").unlink()
    resumed = run(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["frames"] == 300
    assert all(v == pytest.approx(base * 0.2) for v in _lrs(mgr.path_for(300)).values()), _lrs(mgr.path_for(300))
    moved = load_checkpoint(mgr.path_for(300))["learner"]["loss"]
    assert any(not torch.equal(final[k], moved[k]) for k in final if k.startswith("actor"))  # it trained again


def test_constant_schedule_leaves_the_rates_alone(tiny, tmp_path):
    run(compose_cfg(tiny + ["algo=td3"]), run_dir=tmp_path)
    lrs = _lrs(CheckpointManager(tmp_path).path_for(300))
    assert lrs and all(v == pytest.approx(3.0e-4) for v in lrs.values()), lrs


@pytest.mark.parametrize(("override", "message"), [
    ("train.lr_schedule=exponential",
     "train.lr_schedule='exponential' is not known; allowed: constant, linear, cosine"),
    ("train.lr_final_fraction=1.5", "train.lr_final_fraction=1.5 is invalid; expected a number in \\[0, 1\\]"),
])
def test_bad_schedule_is_a_config_error(tiny, tmp_path, override, message):
    with pytest.raises(ConfigError, match=message):
        run(compose_cfg(tiny + ["train.lr_schedule=linear", override]), run_dir=tmp_path)


def test_initial_rates_travel_in_the_optimiser_state():
    """A fresh schedule on an optimiser loaded from an annealed state anneals from the configured rate, and a
    constant one puts the configured rate back (the warm-up fine-tuning of an annealed checkpoint)."""
    from nrnh_torchrl.algorithms.base import OptimGroup, adam

    def groups() -> dict[str, OptimGroup]:
        return {"a": OptimGroup(adam(torch.nn.Linear(2, 1).parameters(), 1e-3), ("loss",))}

    trained = groups()
    assert LRSchedule(trained, "cosine", 0.0, start_frames=0, total_frames=100).apply(100) == pytest.approx(0.0)
    saved = trained["a"].optimizer.state_dict()
    assert saved["param_groups"][0]["lr"] == pytest.approx(0.0)
    for kind, factor in (("linear", 0.5), ("constant", 1.0)):
        loaded = groups()
        sched = LRSchedule(loaded, kind, 0.0, start_frames=0, total_frames=100)
        loaded["a"].optimizer.load_state_dict(saved)  # after the schedule is built, as on resume
        sched.apply(50)
        assert loaded["a"].optimizer.param_groups[0]["lr"] == pytest.approx(1e-3 * factor)


def test_warm_up_fine_tuning_uses_the_configured_rates_and_fresh_scenes(tiny):
    from omegaconf import OmegaConf

    from nrnh_torchrl.evaluation.suites import SuiteEntry
    from nrnh_torchrl.spherenav.finetune import finetune_config

    trained = OmegaConf.to_container(compose_cfg(tiny + ["train.lr_schedule=cosine",
                                                        "train.failed_scene_replay.prob=0.3"]), resolve=True)
    entry = SuiteEntry(id="WU-D", axis="warm_up", env=trained["env"], seed=5, params={}, train_seed=7)
    cfg = finetune_config(trained, entry, {"gradient_steps": 20, "frames_per_batch": 10})
    assert cfg["train"]["lr_schedule"] == "constant" and trained["train"]["lr_schedule"] == "cosine"
    # nor does it replay failed scenes: the suite's protocol draws every scene afresh
    assert cfg["train"]["failed_scene_replay"] is None and trained["train"]["failed_scene_replay"]["prob"] == 0.3


def test_schedule_on_a_method_without_optimisers_is_refused():
    from omegaconf import OmegaConf

    from nrnh_torchrl.core.config_check import check_config

    cfg = OmegaConf.to_container(compose_cfg(["env=ur3_reach", "algo=sarsa", "train.lr_schedule=linear"]), resolve=True)
    with pytest.raises(ConfigError, match="train.lr_schedule='linear' applies to off-policy training.*'tabular'"):
        check_config(cfg)
