"""Curriculum gate decisions, stage hand-over of weights and carry-over switches, gate log, resume."""

import json
import math

import pytest
import torch

from envs.sphere_nav.env import SphereNavEnv
from envs.sphere_nav.stage_mixture import StageMixtureEnv
from nrnh_torchrl.core.envs import gym_unwrapped
from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.core.offpolicy import OffPolicyPhase
from nrnh_torchrl.spherenav.curriculum import STATE_FILE, curriculum_job
from nrnh_torchrl.spherenav.gate import Gate
from nrnh_torchrl.spherenav.rehearsal import rehearsed_stages, training_env_config
from tests.conftest import compose_cfg


def ev(sr, cr=0.0, ret=100.0):
    return {"success_rate": sr, "collision_rate": cr, "mean_return": ret}


GATE = Gate(success_rate=0.75, collision_rate=0.15, window=3, max_success_std=0.05, max_return_cv=0.25)


def test_gate_advances_on_stable_good_history():
    d = GATE.decide([ev(0.9), ev(0.92), ev(0.91)], frames=400, min_frames=300, max_frames=500)
    assert d.decision == "advance"


@pytest.mark.parametrize(
    "history, frames, why",
    [
        ([ev(0.9), ev(0.92), ev(0.91)], 200, "minimum budget"),
        ([ev(0.9), ev(0.6)], 400, "SR 0.60 < 0.75"),
        ([ev(0.9), ev(0.9), ev(0.9, cr=0.2)], 400, "CR 0.20 > 0.15"),
        ([ev(0.9), ev(0.9)], 400, "stability window"),
        ([ev(0.5), ev(1.0), ev(0.8)], 400, "SR std"),
        ([ev(0.9, ret=10.0), ev(0.9, ret=200.0), ev(0.9, ret=100.0)], 400, "return std"),
    ],
)
def test_gate_holds_with_reason(history, frames, why):
    d = GATE.decide(history, frames=frames, min_frames=300, max_frames=500)
    assert d.decision == "hold" and why in d.reason


def test_gate_stops_at_budget():
    d = GATE.decide([ev(0.2), ev(0.3), ev(0.25)], frames=500, min_frames=300, max_frames=500)
    assert d.decision == "budget" and "maximum budget" in d.reason


CUR = [
    "pipeline=curriculum",
    "curriculum.order=[stage1,stage2]",
    "curriculum.budget_scale=0.001",
    "curriculum.gate.episodes=2",
    "curriculum.gate.every_frames=1000000000",
    "logger=csv",
    "train.progress_bar=false",
    "train.init_random_frames=100",
    "train.checkpoint_every_frames=100",
    "algo.hidden_sizes=[32,32]",
    "algo.batch_size=32",
    "algo.buffer_size=5000",
    "curriculum.stages.stage1.params.max_steps=60",
    "curriculum.stages.stage2.params.max_steps=60",
]


@pytest.fixture
def stage_probe(monkeypatch):
    """Record the actor weights, temperature and replay size at the start and end of every stage."""
    records = []
    original = OffPolicyPhase.run

    def probe(self, *args, **kwargs):
        snap = lambda: {  # noqa: E731
            "actor": [p.detach().clone() for p in self.parts.loss.actor_network_params.values(True, True)],
            "log_alpha": float(self.parts.loss.log_alpha.detach()),
            "replay": len(self.replay),
            "updates": self.learner.updates,
        }
        start = snap()
        out = original(self, *args, **kwargs)
        records.append({"start": start, "end": snap()})
        return out

    monkeypatch.setattr(OffPolicyPhase, "run", probe)
    return records


def run_curriculum(tmp_path, extra, monkeypatch):
    monkeypatch.setattr("nrnh_torchrl.spherenav.curriculum.hydra_run_dir", lambda: tmp_path)
    return curriculum_job(compose_cfg(CUR + extra))


def test_weights_and_carry_hand_over(tmp_path, monkeypatch, stage_probe):
    summary = run_curriculum(tmp_path, [], monkeypatch)
    assert list(summary["stages"]) == ["stage1", "stage2"]
    assert summary["frames"] == 500 + 800
    s1, s2 = stage_probe
    # weights carry: stage 2 starts exactly where stage 1 ended, and stage 1 really trained them
    assert all(torch.equal(a, b) for a, b in zip(s1["end"]["actor"], s2["start"]["actor"]))
    assert not all(torch.equal(a, b) for a, b in zip(s1["start"]["actor"], s1["end"]["actor"]))
    # default carries the replay buffer and the temperature
    assert s2["start"]["replay"] == s1["end"]["replay"] == 500
    assert s2["start"]["log_alpha"] == s1["end"]["log_alpha"] != 0.0
    rows = json.loads((tmp_path / "gate_log.json").read_text())
    assert [r["stage"] for r in rows] == ["stage1", "stage2"] and rows[-1]["decision"] == "budget"
    assert (tmp_path / "gate_log.csv").read_text().count("\n") == 3
    report = (tmp_path / "curriculum.md").read_text().splitlines()
    stage1 = next(line for line in report if line.startswith("| stage1 |"))
    assert "| 500 | budget |" in stage1 and stage1.endswith("| 0.81 / 0.09 / 420.8 / 234.2 ± 416.5 |")
    assert "Table 14" in report[2]


def test_later_stages_skip_random_frames_by_default(tmp_path, monkeypatch, stage_probe):
    run_curriculum(tmp_path, [], monkeypatch)
    s1, s2 = stage_probe
    # stage 1: random actions (and no updates) before 100 frames; stage 2: an update per frame from the start
    assert s1["end"]["updates"] - s1["start"]["updates"] < 500
    assert s2["end"]["updates"] - s2["start"]["updates"] == 800


def test_later_stage_random_frames_are_configurable(tmp_path, monkeypatch, stage_probe):
    run_curriculum(tmp_path, ["curriculum.later_init_random_frames=200"], monkeypatch)
    _, s2 = stage_probe
    assert s2["end"]["updates"] - s2["start"]["updates"] == 800 - 150


def test_reset_switches(tmp_path, monkeypatch, stage_probe):
    run_curriculum(tmp_path, ["curriculum.carry.replay=false", "curriculum.carry.entropy=false"], monkeypatch)
    s1, s2 = stage_probe
    assert s2["start"]["replay"] == 0
    assert s2["start"]["log_alpha"] == pytest.approx(math.log(1.0)) != s1["end"]["log_alpha"]


def test_resume_mid_stage(tmp_path, monkeypatch):
    full = run_curriculum(tmp_path, [], monkeypatch)
    state = json.loads((tmp_path / STATE_FILE).read_text())
    # pretend the run was killed during stage 2 after its 300-frame checkpoint
    del state["stages"]["stage2"]
    state["total_frames"] = 500
    (tmp_path / STATE_FILE).write_text(json.dumps(state))
    ckpts = sorted((tmp_path / "stage2" / "checkpoints").glob("ckpt_*.pt"))
    for path in ckpts:
        if int(path.stem.split("_")[1]) > 300:
            path.unlink()
    resumed = curriculum_job(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["frames"] == full["frames"]
    assert resumed["stages"]["stage2"]["frames"] == 800


def test_a_moved_run_folder_resumes(tmp_path, monkeypatch, stage_probe):
    first = tmp_path / "first"
    full = run_curriculum(first, [], monkeypatch)
    state = json.loads((first / STATE_FILE).read_text())
    # the state file names each finished stage's checkpoint inside the run folder
    assert state["stages"]["stage1"]["checkpoint"] == "stage1/checkpoints/ckpt_0000000500.pt"
    # an older state file named it by its absolute path, on a machine the folder has since left
    state["stages"]["stage1"]["checkpoint"] = "/elsewhere/run/stage1/checkpoints/ckpt_0000000500.pt"
    del state["stages"]["stage2"]
    state["total_frames"] = 500
    (first / STATE_FILE).write_text(json.dumps(state))
    for path in (first / "stage2" / "checkpoints").glob("ckpt_*.pt"):
        path.unlink()
    moved = tmp_path / "moved"
    first.rename(moved)
    s1_end = stage_probe[0]["end"]
    stage_probe.clear()
    resumed = curriculum_job(compose_cfg([f"resume={moved}"]))
    (s2,) = stage_probe
    assert all(torch.equal(a, b) for a, b in zip(s1_end["actor"], s2["start"]["actor"], strict=True))
    assert resumed["frames"] == full["frames"]
    (moved / "stage1" / "checkpoints" / "ckpt_0000000500.pt").unlink()
    state = json.loads((moved / STATE_FILE).read_text())
    del state["stages"]["stage2"]
    (moved / STATE_FILE).write_text(json.dumps(state))
    with pytest.raises(CheckpointError, match="stage1 finished with checkpoint /elsewhere/run/stage1/"):
        curriculum_job(compose_cfg([f"resume={moved}"]))


def test_resume_between_stages_carries_the_saved_replay(tmp_path, monkeypatch, stage_probe):
    run_curriculum(tmp_path, ["train.save_replay_buffer=true"], monkeypatch)
    state = json.loads((tmp_path / STATE_FILE).read_text())
    # pretend the run was killed after stage 1 finished, before stage 2 wrote any checkpoint
    del state["stages"]["stage2"]
    state["total_frames"] = 500
    (tmp_path / STATE_FILE).write_text(json.dumps(state))
    for path in (tmp_path / "stage2" / "checkpoints").glob("ckpt_*.pt"):
        path.unlink()
    s1_end = stage_probe[0]["end"]
    stage_probe.clear()
    resumed = curriculum_job(compose_cfg([f"resume={tmp_path}"]))
    (s2,) = stage_probe
    assert s2["start"]["replay"] == 500  # stage 1's transitions, read back from its last checkpoint
    # and stage 1's trained agent, not freshly initialised weights
    assert all(torch.equal(a, b) for a, b in zip(s1_end["actor"], s2["start"]["actor"], strict=True))
    assert s2["start"]["log_alpha"] == s1_end["log_alpha"]
    assert resumed["stages"]["stage2"]["frames"] == 800


def test_fork_from_a_finished_stage(tmp_path, monkeypatch, stage_probe, caplog):
    first, fork = tmp_path / "first", tmp_path / "fork"
    run_curriculum(first, ["curriculum.order=[stage1]"], monkeypatch)
    s1_end = stage_probe[0]["end"]
    stage_probe.clear()
    summary = run_curriculum(fork, ["curriculum.order=[stage2]", f"curriculum.start_from={first / 'stage1'}",
                                    "curriculum.carry.entropy=false"], monkeypatch)
    (s2,) = stage_probe
    assert list(summary["stages"]) == ["stage2"]
    # stage 2 starts from stage 1's trained agent, with the temperature reset as asked
    assert all(torch.equal(a, b) for a, b in zip(s1_end["actor"], s2["start"]["actor"], strict=True))
    assert s2["start"]["log_alpha"] == pytest.approx(0.0) != s1_end["log_alpha"]
    # handed over as at a stage boundary: no random-action frames, an update per frame from the start
    assert s2["end"]["updates"] - s2["start"]["updates"] == 800
    # the replay cannot carry from a checkpoint that holds none, and the log says so
    assert s2["start"]["replay"] == 0
    assert "holds no replay buffer (it was written with train.save_replay_buffer=false)" in caplog.text
    with pytest.raises(CheckpointError, match="no such checkpoint file or stage folder"):
        run_curriculum(tmp_path / "bad", ["curriculum.order=[stage2]", f"curriculum.start_from={tmp_path / 'x'}"],
                       monkeypatch)


def test_rehearsal_trains_later_stages_on_a_mixture_and_gates_on_the_stage(tmp_path, monkeypatch):
    seen = []
    original = OffPolicyPhase.run

    def probe(self, *args, **kwargs):
        out = original(self, *args, **kwargs)
        seen.append((gym_unwrapped(self.train_env), gym_unwrapped(self.eval_env)))
        return out

    monkeypatch.setattr(OffPolicyPhase, "run", probe)
    summary = run_curriculum(tmp_path, ["curriculum.rehearsal.fraction=0.5"], monkeypatch)
    (train1, eval1), (train2, eval2) = seen
    # stage 1 has nothing before it; stage 2 trains on stages 2 and 1 half-and-half, and is gated on stage 2 alone
    assert isinstance(train1, SphereNavEnv) and isinstance(eval1, SphereNavEnv)
    assert isinstance(train2, StageMixtureEnv) and list(train2.weights) == [0.5, 0.5]
    assert [m.preset for m in train2.members] == ["stage2", "stage1"]
    assert isinstance(eval2, SphereNavEnv) and eval2.preset == "stage2"
    assert summary["stages"]["stage2"]["frames"] == 800


def test_rehearsal_config_choices():
    cur = compose_cfg(CUR)["curriculum"]
    cur = {**cur, "rehearsal": {"fraction": 0.3, "stages": None}}
    assert rehearsed_stages(cur, "stage1") == []
    assert rehearsed_stages(cur, "stage4") == ["stage1", "stage2", "stage3"]
    assert training_env_config(cur, "stage1") is cur["stages"]["stage1"]
    mix = training_env_config(cur, "stage3")
    assert mix["params"]["weights"] == pytest.approx([0.7, 0.15, 0.15])
    assert [m["preset"] for m in mix["params"]["members"]] == ["stage3", "stage1", "stage2"]
    only = {**cur, "rehearsal": {"fraction": 0.3, "stages": ["stage1", "stage6"]}}
    assert rehearsed_stages(only, "stage6") == ["stage1"]
    off = {**cur, "rehearsal": {"fraction": 0.0, "stages": None}}
    assert training_env_config(off, "stage5") is cur["stages"]["stage5"]


@pytest.mark.parametrize(
    "override, match",
    [
        ("curriculum.rehearsal.fraction=1.0", r"rehearsal.fraction=1.0 is invalid; allowed: a number in \[0, 1\)"),
        ("curriculum.rehearsal.fraction=-0.1", "fraction=-0.1 is invalid"),
        ("curriculum.rehearsal.stages=[stage9]", "rehearsal.stages names 'stage9'; known stages: stage1, stage2"),
    ],
)
def test_bad_rehearsal_config_fails_at_start(tmp_path, monkeypatch, override, match):
    with pytest.raises(ConfigError, match=match):
        run_curriculum(tmp_path, [override], monkeypatch)
