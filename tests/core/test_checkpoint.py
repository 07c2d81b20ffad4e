import pytest
import torch

from nrnh_torchrl.core.checkpoint import CheckpointManager, load_checkpoint, resolve_resume
from nrnh_torchrl.core.errors import CheckpointError


def test_atomic_save_keeps_newest_and_leaves_no_tmp(tmp_path):
    mgr = CheckpointManager(tmp_path, keep=2)
    for frames in (100, 200, 300):
        mgr.save({"w": torch.full((3,), float(frames))}, frames)
    names = [p.name for p in mgr.list()]
    assert names == ["ckpt_0000000200.pt", "ckpt_0000000300.pt"]
    assert not list((tmp_path / "checkpoints").glob("*.tmp"))
    path, state = mgr.latest_good()
    assert path.name == "ckpt_0000000300.pt" and state["w"][0] == 300


def test_corrupt_checkpoint_names_file_and_resume_falls_back(tmp_path):
    mgr = CheckpointManager(tmp_path, keep=3)
    mgr.save({"w": 1}, 100)
    good = mgr.save({"w": 2}, 200)
    bad = mgr.path_for(300)
    bad.write_bytes(good.read_bytes()[:50])  # a truncated file, as a kill mid-write without tmp+rename would leave
    with pytest.raises(CheckpointError, match="ckpt_0000000300.pt"):
        load_checkpoint(bad)
    run_dir, path, state = resolve_resume(tmp_path)
    assert run_dir == tmp_path and path == good and state["w"] == 2


def test_resume_errors_are_clear(tmp_path):
    with pytest.raises(CheckpointError, match="no loadable checkpoint"):
        resolve_resume(tmp_path)
    with pytest.raises(CheckpointError, match="no such run folder"):
        resolve_resume(tmp_path / "nope")
    foreign = tmp_path / "foreign.pt"
    torch.save({"hello": 1}, foreign)
    with pytest.raises(CheckpointError, match="not an nrnh-torchrl checkpoint"):
        load_checkpoint(foreign)


def _buffer(size: int):
    from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
    from torchrl.data.replay_buffers import RandomSampler

    return TensorDictReplayBuffer(storage=LazyTensorStorage(size), sampler=RandomSampler(), batch_size=8)


@pytest.mark.parametrize("stored", [30, 100, 250], ids=["part_filled", "exactly_full", "wrapped"])
def test_compact_replay_round_trip(stored):
    """Only the filled rows are saved; the restored buffer samples and continues writing like the original."""
    from tensordict import TensorDict

    from nrnh_torchrl.core.checkpoint import compact_replay_state, expand_replay_state

    rb = _buffer(100)
    data = TensorDict({"observation": torch.arange(stored * 3.0).reshape(stored, 3),
                       ("next", "done"): torch.zeros(stored, 1, dtype=torch.bool)}, [stored])
    rb.extend(data)
    saved = compact_replay_state(rb)
    assert saved["state"]["_storage"]["_storage"]["observation"].shape[0] == min(stored, 100)
    copy = _buffer(100)
    copy.load_state_dict(expand_replay_state(saved, 100))
    assert len(copy) == len(rb)
    more = TensorDict({"observation": -torch.ones(7, 3), ("next", "done"): torch.ones(7, 1, dtype=torch.bool)}, [7])
    rb.extend(more)
    copy.extend(more)
    torch.manual_seed(0)
    a = rb.sample()
    torch.manual_seed(0)
    b = copy.sample()
    assert torch.equal(a["observation"], b["observation"]) and torch.equal(a["next", "done"], b["next", "done"])
    assert torch.equal(rb.storage[: len(rb)]["observation"], copy.storage[: len(copy)]["observation"])


def test_a_flipped_byte_inside_a_tensor_is_caught_by_the_recorded_hash(tmp_path):
    """The damage torch.load cannot see: the zip is intact, one weight changed. The hash refuses the file, and
    resume falls back to the previous checkpoint."""
    manager = CheckpointManager(tmp_path, keep=3)
    weights = torch.arange(4096, dtype=torch.float32)
    manager.save({"w": weights}, 100)
    path = manager.save({"w": weights + 1}, 200)
    data = bytearray(path.read_bytes())
    offset = data.find((weights + 1)[2048:2049].numpy().tobytes())
    assert offset > 0
    data[offset] ^= 0x01
    path.write_bytes(bytes(data))
    (tmp_path / "unverified.pt").write_bytes(bytes(data))
    assert not torch.equal(torch.load(tmp_path / "unverified.pt", weights_only=True)["w"], weights + 1)  # loads!
    with pytest.raises(CheckpointError, match=r"does not match the SHA-256 recorded in ckpt_0000000200.pt.sha256"):
        load_checkpoint(path)
    found, state = manager.latest_good()
    assert found.name == "ckpt_0000000100.pt" and torch.equal(state["w"], weights)


def test_old_checkpoints_go_with_their_hashes(tmp_path):
    manager = CheckpointManager(tmp_path, keep=1)
    manager.save({"x": 1}, 1)
    manager.save({"x": 2}, 2)
    assert sorted(p.name for p in (tmp_path / "checkpoints").iterdir()) == ["ckpt_0000000002.pt",
                                                                            "ckpt_0000000002.pt.sha256"]


def test_a_full_disk_stops_with_one_line_and_loses_nothing(tmp_path, monkeypatch):
    import errno

    manager = CheckpointManager(tmp_path, keep=3)
    first = manager.save({"w": torch.ones(3)}, 100)

    def full_disk(obj, fh):
        fh.write(b"part of a checkpoint")
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(torch, "save", full_disk)
    with pytest.raises(CheckpointError, match=r"could not write .*ckpt_0000000200.pt \(No space left on device\); "
                                              r"the files written before it are intact"):
        manager.save({"w": torch.zeros(3)}, 200)
    monkeypatch.undo()
    names = sorted(p.name for p in (tmp_path / "checkpoints").iterdir())
    assert names == ["ckpt_0000000100.pt", "ckpt_0000000100.pt.sha256"]  # no .tmp, the earlier one intact
    assert torch.equal(load_checkpoint(first)["w"], torch.ones(3))


def test_a_read_only_run_folder_is_refused_before_the_run_starts(tmp_path):
    import os

    from nrnh_torchrl.core.errors import ConfigError
    from nrnh_torchrl.core.run_logger import run_lock

    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        if os.access(folder, os.W_OK):
            pytest.skip("this user writes into read-only folders (root without a capability drop)")
        with pytest.raises(ConfigError, match="is not writable"):
            with run_lock(folder):
                pass
    finally:
        folder.chmod(0o700)
