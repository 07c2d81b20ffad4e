"""Crash-proof runs: ``train.py`` killed with SIGKILL at seeded random points resumes to the uninterrupted result.

Every run here is a real ``train.py`` subprocess (Hydra, atomic checkpoints, the CLI's exit codes). With
``train.exact_resume=true`` and ``train.save_replay_buffer=true`` a resumed run must end with the same frames,
episodes, updates, checkpoint list, evaluation history and final weights as a run that was never killed. A run
killed before its first checkpoint cannot be resumed: ``resume=`` exits with status 2 and says to start again,
and starting the same command again gives the reference result.
"""

from __future__ import annotations

import contextlib
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import torch

from tests.conftest import ROOT, TINY, run_train_subprocess

FRAMES, EVERY = 600, 100
RUN = [a for a in TINY if not a.startswith(("logger", "train.total_frames"))] + [
    "env=spherenav_final",
    "logger=none",
    f"train.total_frames={FRAMES}",
    f"train.checkpoint_every_frames={EVERY}",
    "train.save_replay_buffer=true",
    "++train.exact_resume=true",
]
COMPARED = ("frames", "episodes", "updates", "checkpoints", "eval", "eval_history")
# fields of summary.json that differ between two identical runs by nature
NOT_REPRODUCIBLE = {"wall_time_s", "run_dir", "resumed_from"}

# Kill points, drawn once from a seeded RNG: (name, checkpoint index to wait for (0 = none), extra delay in s).
_rng = random.Random(20261213)
KILL_POINTS = [
    ("before_any_checkpoint", 0, 0.0),
    ("after_first_checkpoint", 1, 0.0),
    ("mid_run", _rng.randint(2, FRAMES // EVERY - 1), round(_rng.uniform(0.0, 0.15), 3)),
]


def _ckpt(run_dir: Path, index: int) -> Path:
    return run_dir / "checkpoints" / f"ckpt_{index * EVERY:010d}.pt"


def _summary(run_dir: Path) -> dict:
    return json.loads((run_dir / "summary.json").read_text())


def _start(run_dir: Path, cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT), WANDB_MODE="offline")
    return subprocess.Popen([sys.executable, str(ROOT / "train.py"), *RUN, f"hydra.run.dir={run_dir}"], cwd=cwd,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _kill_at(proc: subprocess.Popen, run_dir: Path, index: int, delay: float, timeout: float = 120.0) -> None:
    """SIGKILL ``proc`` once checkpoint ``index`` exists (index 0: once Hydra has written the run folder)."""
    marker = _ckpt(run_dir, index) if index else run_dir / ".hydra" / "config.yaml"
    t0 = time.monotonic()
    while not marker.exists():
        if proc.poll() is not None:
            pytest.fail(f"train.py ended (rc {proc.returncode}) before the kill point {marker.name}: "
                        f"{proc.stderr.read()[-2000:]}")
        if time.monotonic() - t0 > timeout:
            proc.kill()
            pytest.fail(f"no {marker} after {timeout} s")
        time.sleep(0.005)
    time.sleep(delay)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL, "the run finished before it could be killed"
    assert not (run_dir / "summary.json").exists()


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> Path:
    """One uninterrupted run of the same command."""
    cwd = tmp_path_factory.mktemp("reference")
    proc = run_train_subprocess(RUN + [f"hydra.run.dir={cwd / 'run'}"], cwd=cwd)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return cwd / "run"


def _assert_same_run(run_dir: Path, reference: Path) -> None:
    got, want = _summary(run_dir), _summary(reference)
    for key in COMPARED:
        assert got[key] == want[key], key
    assert got["checkpoints"][-1] == f"ckpt_{FRAMES:010d}.pt"
    # the final weights too, not just the evaluation they produced
    a = torch.load(run_dir / "checkpoints" / got["checkpoints"][-1], weights_only=False)["learner"]["loss"]
    b = torch.load(reference / "checkpoints" / want["checkpoints"][-1], weights_only=False)["learner"]["loss"]
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


@pytest.mark.parametrize("name,index,delay", KILL_POINTS, ids=[k[0] for k in KILL_POINTS])
def test_sigkill_then_resume_matches_uninterrupted_run(name, index, delay, reference, tmp_path):
    run_dir = tmp_path / "run"
    _kill_at(_start(run_dir, tmp_path), run_dir, index, delay)
    resume = run_train_subprocess([f"resume={run_dir}", f"hydra.run.dir={tmp_path / 'resume'}"], cwd=tmp_path)
    if index == 0:
        assert not _ckpt(run_dir, 1).exists(), "kill point was meant to be before the first checkpoint"
        # decided behaviour: nothing to resume from is a clear one-line error, and the same command starts over
        assert resume.returncode == 2, resume.stderr[-2000:]
        line = resume.stderr.strip().splitlines()[-1]
        assert line.startswith("error: resume=") and "no loadable checkpoint" in line and "without resume=" in line
        again = run_train_subprocess(RUN + [f"hydra.run.dir={run_dir}"], cwd=tmp_path)
        assert again.returncode == 0, again.stderr[-3000:]
    else:
        assert resume.returncode == 0, resume.stderr[-3000:]
        assert _summary(run_dir)["resumed_from"] == str(run_dir)
    _assert_same_run(run_dir, reference)


def test_killed_twice_while_resuming_still_matches(reference, tmp_path):
    """A resumed run that is killed again resumes again (kill points 2 and 4 of 6 checkpoints)."""
    run_dir = tmp_path / "run"
    _kill_at(_start(run_dir, tmp_path), run_dir, 2, 0.0)
    env = dict(os.environ, PYTHONPATH=str(ROOT), WANDB_MODE="offline")
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), f"resume={run_dir}",
                             f"hydra.run.dir={tmp_path / 'resume1'}"], cwd=tmp_path, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _kill_at(proc, run_dir, 4, 0.0)
    resume = run_train_subprocess([f"resume={run_dir}", f"hydra.run.dir={tmp_path / 'resume2'}"], cwd=tmp_path)
    assert resume.returncode == 0, resume.stderr[-3000:]
    _assert_same_run(run_dir, reference)


def test_same_seed_same_summary_json(reference, tmp_path):
    """Two fresh processes with one seed write the same summary.json, except the fields listed as not reproducible."""
    proc = run_train_subprocess(RUN + [f"hydra.run.dir={tmp_path / 'again'}"], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    a, b = _summary(reference), _summary(tmp_path / "again")
    assert a.keys() == b.keys() and NOT_REPRODUCIBLE <= a.keys()
    assert {k: v for k, v in a.items() if k not in NOT_REPRODUCIBLE} == {
        k: v for k, v in b.items() if k not in NOT_REPRODUCIBLE
    }
    assert a["wall_time_s"] > 0 and a["run_dir"] != b["run_dir"]


def test_default_settings_are_deterministic_too(tmp_path):
    """Without exact_resume (the default training loop) the same seed still gives the same summary.json."""
    base = [a for a in RUN if "exact_resume" not in a and "save_replay" not in a] + ["train.total_frames=300"]
    runs = []
    for name in ("a", "b"):
        proc = run_train_subprocess(base + [f"hydra.run.dir={tmp_path / name}"], cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr[-3000:]
        runs.append({k: v for k, v in _summary(tmp_path / name).items() if k not in NOT_REPRODUCIBLE})
    assert runs[0] == runs[1]


def test_broken_newest_checkpoints_fall_back_to_the_last_good_one(reference, tmp_path):
    """Truncated newest, garbled second newest and a half-written .tmp: resume names them and uses the third."""
    run_dir = tmp_path / "run"
    shutil.copytree(reference, run_dir)
    (run_dir / "summary.json").unlink()
    ckpts = run_dir / "checkpoints"
    assert sorted(p.name for p in ckpts.glob("*.pt")) == [f"ckpt_{f:010d}.pt" for f in (400, 500, 600)]
    newest, second = ckpts / f"ckpt_{600:010d}.pt", ckpts / f"ckpt_{500:010d}.pt"
    newest.write_bytes(newest.read_bytes()[:4096])
    second.write_bytes(random.Random(1).randbytes(second.stat().st_size))
    (ckpts / "ckpt_0000000700.pt.tmp").write_bytes(b"half a checkpoint")
    proc = run_train_subprocess([f"resume={run_dir}", f"hydra.run.dir={tmp_path / 'resume'}"], cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    for broken in (newest, second):  # their recorded SHA-256 no longer matches
        assert f"checkpoint {broken} does not match the SHA-256" in out and "falling back" in out
    assert "resuming" in out and "ckpt_0000000400.pt (400 frames)" in out
    _assert_same_run(run_dir, reference)


IN_PROCESS = [a for a in TINY if not a.startswith("logger")] + ["logger=none", "train.save_replay_buffer=true",
                                                                 "++train.exact_resume=true"]


@pytest.mark.parametrize("extra", [
    ["algo=td3"],
    ["algo=ddpg", "algo.buffer_size=60"],  # the replay buffer has wrapped by the 100-frame checkpoint
    ["env=spherenav_stage3", "reward=spherenav_curriculum"],  # static boxes and moving cylinders
    # 20-step episodes all fail, so failed scenes are queued and replayed on both sides of the checkpoint
    ["env=spherenav_stage3", "reward=spherenav_curriculum", "env.params.max_steps=20",
     "train.failed_scene_replay.prob=0.5"],
], ids=["td3", "ddpg_wrapped_replay", "sac_moving_obstacles", "failed_scene_replay"])
def test_exact_resume_in_process(extra, tmp_path):
    """Resumed from its first checkpoint, a run ends exactly like the run that went on (exploration noise,
    replay, obstacle motion); without exact_resume it would not (see the SIGKILL tests' negative check)."""
    from nrnh_torchrl.core.checkpoint import CheckpointManager
    from nrnh_torchrl.core.pipeline import run
    from tests.conftest import compose_cfg

    full = run(compose_cfg(IN_PROCESS + extra), run_dir=tmp_path / "full")
    shutil.copytree(tmp_path / "full" / "checkpoints", tmp_path / "cut" / "checkpoints")
    mgr = CheckpointManager(tmp_path / "cut")
    for path in mgr.list()[1:]:
        path.unlink()
    assert [p.name for p in mgr.list()] == ["ckpt_0000000100.pt"]
    resumed = run(compose_cfg([f"resume={tmp_path / 'cut'}"]))
    assert {k: resumed[k] for k in COMPARED} == {k: full[k] for k in COMPARED}


def test_killed_after_the_final_checkpoint_does_not_evaluate_twice(tmp_path):
    """The last checkpoint carries the final evaluation; resuming from it only rewrites summary.json."""
    from nrnh_torchrl.core.pipeline import run
    from tests.conftest import compose_cfg

    full = run(compose_cfg(IN_PROCESS + ["train.total_frames=200"]), run_dir=tmp_path)
    (tmp_path / "summary.json").unlink()
    resumed = run(compose_cfg([f"resume={tmp_path}"]))
    assert resumed["eval_history"] == full["eval_history"] and len(full["eval_history"]) == 2
    assert resumed["eval"] == full["eval"] and resumed["checkpoints"] == full["checkpoints"]


def test_csv_logs_after_a_resume_match_an_uninterrupted_run(tmp_path):
    """A process killed after logging past its last checkpoint: the resumed run cuts its CSV logs back to that
    checkpoint, so every step appears once, with the values of an uninterrupted run."""
    from nrnh_torchrl.core.pipeline import run
    from tests.conftest import compose_cfg

    overrides = [a for a in TINY if not a.startswith("logger")] + [
        "logger=csv", "train.save_replay_buffer=true", "++train.exact_resume=true"]
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    run(compose_cfg(overrides), run_dir=whole)
    run(compose_cfg(overrides), run_dir=killed)
    last = sorted((killed / "checkpoints").glob("ckpt_*.pt"))[-1]  # as if killed just before writing it
    last.unlink()
    last.with_name(last.name + ".sha256").unlink()
    (killed / "summary.json").unlink()
    run(compose_cfg([f"resume={killed}"]))

    def logs(root: Path) -> dict[str, str]:
        return {str(p.relative_to(root)): p.read_text() for p in sorted(root.glob("logs/*/scalars/**/*.csv"))}

    got, want = logs(killed), logs(whole)
    assert got and got.keys() == want.keys()
    for name, text in got.items():
        steps = [line.split(",")[0] for line in text.splitlines()]
        assert len(steps) == len(set(steps)), f"{name}: a step appears twice"
        assert text == want[name], name


def test_tensorboard_logs_after_a_resume_show_each_step_once_with_the_uninterrupted_values(tmp_path):
    """The same kill for TensorBoard: its event files are append-only, so the resumed run writes TensorBoard's
    purge event, and TensorBoard's reader then shows each step once, with the values of an uninterrupted run."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    from nrnh_torchrl.core.pipeline import run
    from tests.conftest import compose_cfg

    overrides = [a for a in TINY if not a.startswith("logger")] + [
        "logger=tensorboard", "train.save_replay_buffer=true", "++train.exact_resume=true"]
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    run(compose_cfg(overrides), run_dir=whole)
    run(compose_cfg(overrides), run_dir=killed)
    last = sorted((killed / "checkpoints").glob("ckpt_*.pt"))[-1]
    last.unlink()
    last.with_name(last.name + ".sha256").unlink()
    (killed / "summary.json").unlink()
    run(compose_cfg([f"resume={killed}"]))

    def scalars(root: Path) -> dict[str, list[tuple[int, float]]]:
        (folder,) = [p for p in (root / "logs").iterdir() if p.is_dir()]
        acc = EventAccumulator(str(folder), purge_orphaned_data=True)
        acc.Reload()
        return {tag: [(e.step, round(e.value, 5)) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}

    got, want = scalars(killed), scalars(whole)
    assert got and got.keys() == want.keys()
    assert len(list((killed / "logs").rglob("events.out.tfevents.*"))) == 2  # the killed and the resumed process
    for tag, points in got.items():
        steps = [s for s, _ in points]
        assert len(steps) == len(set(steps)), f"{tag}: a step appears twice"
        assert points == want[tag], tag


def test_a_disk_too_small_for_the_kept_checkpoints_is_refused_at_start_up(tmp_path, monkeypatch):
    """Free space for train.keep_checkpoints + 1 checkpoints is checked before training, not found out mid-run."""
    import shutil as _shutil

    from nrnh_torchrl.core import checkpoint
    from nrnh_torchrl.core.errors import ConfigError
    from nrnh_torchrl.core.pipeline import run
    from tests.conftest import compose_cfg

    real = _shutil.disk_usage
    monkeypatch.setattr(checkpoint.shutil, "disk_usage", lambda p: real(p)._replace(free=2_000_000))
    with pytest.raises(ConfigError, match=r"MB free, but 3 kept checkpoints plus the one being written need about"):
        run(compose_cfg(IN_PROCESS + ["algo.buffer_size=20000"]), run_dir=tmp_path)
    assert not list(tmp_path.glob("checkpoints/*.pt"))
    # the same disk holds a run that keeps no replay buffer (its checkpoints are far smaller)
    small = [a for a in IN_PROCESS if "replay_buffer" not in a and "exact_resume" not in a]
    summary = run(compose_cfg(small + ["train.total_frames=200"]), run_dir=tmp_path / "small")
    assert summary["frames"] == 200


@pytest.fixture
def small_disk(tmp_path):
    """A 64 MiB tmpfs made for the test; skipped where this machine may not mount one."""
    mount = tmp_path / "disk"
    mount.mkdir()
    made = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64m", "tmpfs", str(mount)], capture_output=True,
                          text=True)
    if made.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({made.stderr.strip() or 'mount failed'})")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def test_a_disk_that_fills_mid_run_stops_in_one_line_and_loses_nothing(reference, small_disk, tmp_path):
    """The disk fills after the first checkpoint: the run stops at the next one with one line (exit 2), the first
    checkpoint stays whole and verified, no ``.tmp`` is left, and once space is freed the run resumes to the
    uninterrupted result."""
    from nrnh_torchrl.core.checkpoint import load_checkpoint

    run_dir = small_disk / "run"
    proc = _start(run_dir, tmp_path)
    first = _ckpt(run_dir, 1)
    t0 = time.monotonic()
    while not first.with_name(first.name + ".sha256").exists() or not first.exists():
        assert proc.poll() is None, proc.stderr.read()[-2000:]
        assert time.monotonic() - t0 < 120
        time.sleep(0.005)
    filler = small_disk / "filler"
    with open(filler, "wb", buffering=0) as fh:  # take every byte that is left
        for size in (1 << 20, 4096, 1):
            with contextlib.suppress(OSError):
                while True:
                    fh.write(b"\0" * size)
    _, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 2, stderr[-2000:]
    line = stderr.strip().splitlines()[-1]
    assert line.startswith("error: ") and "No space left on device" in line
    assert not list(run_dir.rglob("*.tmp")), list(run_dir.rglob("*.tmp"))
    assert load_checkpoint(first)["progress"]["frames"] == EVERY  # whole, and its hash matches
    filler.unlink()
    resume = run_train_subprocess([f"resume={run_dir}"], cwd=tmp_path)
    assert resume.returncode == 0, resume.stderr[-3000:]
    _assert_same_run(run_dir, reference)


def test_killed_during_the_final_evaluation_resumes_to_the_uninterrupted_result(tmp_path):
    """SIGKILL while the final evaluation runs (after the last periodic checkpoint, before the final one): the
    resumed run evaluates again from that checkpoint and ends exactly like a run that was never killed."""
    args = [*RUN, "eval.final_episodes=30"]
    whole = run_train_subprocess([*args, f"hydra.run.dir={tmp_path / 'whole'}"], cwd=tmp_path)
    assert whole.returncode == 0, whole.stderr[-3000:]
    run_dir = tmp_path / "run"
    env = dict(os.environ, PYTHONPATH=str(ROOT), WANDB_MODE="offline")
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), *args, f"hydra.run.dir={run_dir}"],
                            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    log, t0 = run_dir / "train.log", time.monotonic()
    while not (log.is_file() and "final evaluation" in log.read_text()):
        assert proc.poll() is None, f"ended before its final evaluation: {proc.stderr.read()[-2000:]}"
        assert time.monotonic() - t0 < 180
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL and not (run_dir / "summary.json").exists()
    assert not _ckpt(run_dir, FRAMES // EVERY).exists()  # killed before the final checkpoint
    resume = run_train_subprocess([f"resume={run_dir}"], cwd=tmp_path)
    assert resume.returncode == 0, resume.stderr[-3000:]
    _assert_same_run(run_dir, tmp_path / "whole")
