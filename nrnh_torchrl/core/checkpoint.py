"""Atomic, verified checkpoints: written to a temporary file, fsynced, then renamed over the final name, with the
file's SHA-256 beside it (``<name>.sha256``, renamed into place first).

A killed run therefore leaves either the previous or the new checkpoint, never half of one; a checkpoint that
fails to load, or whose bytes no longer match their recorded hash (a flipped bit inside a tensor loads without
error otherwise), is reported by file name and resume falls back to the previous good one.
"""

from __future__ import annotations

import copy
import hashlib
import logging
import os
import re
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

from nrnh_torchrl.core.errors import CheckpointError, ConfigError

log = logging.getLogger(__name__)
CKPT_DIR = "checkpoints"
_PATTERN = re.compile(r"^ckpt_(\d{10})\.pt$")
FORMAT_VERSION = 1
# the checkpoint size estimate is rough (pickling overhead, counters, the RNG states): ask for this much more
DISK_MARGIN = 1.25


DIGEST_SUFFIX = ".sha256"


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def digest_path(path: Path) -> Path:
    return path.with_name(path.name + DIGEST_SUFFIX)


def _write_synced(path: Path, write: Callable[[Any], None]) -> None:
    with open(path, "wb") as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())


def atomic_save(obj: Any, path: Path, digest: bool = True) -> None:
    """torch.save to ``path`` so that readers never observe a partial file; with ``digest``, its SHA-256 goes to
    ``<path>.sha256`` (moved into place before the file: a crash between the two leaves a hash without its file, or
    an old file beside a new hash, which loading then refuses, never an unverified new file)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp_digest = digest_path(tmp)
    try:
        _write_synced(tmp, lambda fh: torch.save(obj, fh))
        if digest:
            hexdigest = file_sha256(tmp)
            _write_synced(tmp_digest, lambda fh: fh.write(hexdigest.encode() + b"\n"))
            os.replace(tmp_digest, digest_path(path))
        os.replace(tmp, path)
    except OSError as exc:  # a full disk or a folder made read-only: nothing half-written stays behind
        tmp.unlink(missing_ok=True)
        tmp_digest.unlink(missing_ok=True)
        raise CheckpointError(f"could not write {path} ({exc.strerror or exc}); the files written before it are "
                              "intact: free the space (or fix the folder's permissions) and resume the run") from exc
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def load_checkpoint(path: Path) -> dict:
    """Load one checkpoint or raise CheckpointError naming the file and what is wrong with it."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"checkpoint {path} does not exist")
    recorded = digest_path(path)
    if recorded.is_file():
        expected = recorded.read_text().strip()
        if file_sha256(path) != expected:
            raise CheckpointError(f"checkpoint {path} does not match the SHA-256 recorded in {recorded.name} (its "
                                  "bytes changed after it was written: the file is damaged)")
    try:
        state = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as exc:  # truncated zip, bad pickle, ...
        raise CheckpointError(f"checkpoint {path} is truncated or corrupt ({type(exc).__name__}: {exc})") from exc
    if not isinstance(state, dict) or state.get("format") != FORMAT_VERSION:
        raise CheckpointError(f"checkpoint {path} is not an nrnh-torchrl checkpoint (format {FORMAT_VERSION})")
    return state


def check_disk_room(run_dir: Path, checkpoint_bytes: int, keep: int) -> None:
    """Refuse to start when the run folder's disk cannot hold ``keep`` + 1 checkpoints of about
    ``checkpoint_bytes`` (a new checkpoint is written in full before the oldest kept one is removed), counting
    the checkpoints already there; better one line now than a full disk hours into the run."""
    run_dir = Path(run_dir)
    existing = sum(p.stat().st_size for p in CheckpointManager(run_dir).list())
    need = (max(1, int(keep)) + 1) * int(checkpoint_bytes * DISK_MARGIN) - existing
    probe = run_dir if run_dir.exists() else next(p for p in run_dir.parents if p.exists())
    free = shutil.disk_usage(probe).free
    if need > free:
        mb = 1024 * 1024
        raise ConfigError(f"run folder {run_dir}: {free / mb:.1f} MB free, but {keep} kept checkpoints plus the one "
                          f"being written need about {need / mb:.1f} MB ({checkpoint_bytes / mb:.1f} MB each); free "
                          "space, lower train.keep_checkpoints, or set train.save_replay_buffer=false")


class CheckpointManager:
    """Numbered checkpoints ``ckpt_<frames>.pt`` in ``<run dir>/checkpoints``, keeping the newest few."""

    def __init__(self, run_dir: Path, keep: int = 3) -> None:
        self.dir = Path(run_dir) / CKPT_DIR
        self.keep = max(1, int(keep))

    def path_for(self, frames: int) -> Path:
        return self.dir / f"ckpt_{frames:010d}.pt"

    def list(self) -> list[Path]:
        if not self.dir.is_dir():
            return []
        return sorted(p for p in self.dir.iterdir() if _PATTERN.match(p.name))

    def save(self, state: dict, frames: int) -> Path:
        state = {"format": FORMAT_VERSION, **state}
        path = self.path_for(frames)
        atomic_save(state, path)
        for old in self.list()[: -self.keep]:
            old.unlink(missing_ok=True)
            digest_path(old).unlink(missing_ok=True)
        return path

    def latest_good(self) -> tuple[Path, dict] | None:
        """Newest checkpoint that loads; broken ones are reported and skipped."""
        for path in reversed(self.list()):
            try:
                return path, load_checkpoint(path)
            except CheckpointError as exc:
                log.warning("%s; falling back to the previous checkpoint", exc)
        return None


def compact_replay_state(replay: Any) -> dict:
    """A replay buffer's ``state_dict()`` without the rows its storage has not filled yet.

    LazyTensorStorage allocates all ``algo.buffer_size`` rows at the first write and torchrl saves every one: with
    the default 1e6-transition SAC buffer a checkpoint weighed 270 MB after 200 frames. Only the first ``_len``
    rows can be sampled, so those are all that is kept; :func:`expand_replay_state` pads them back.
    """
    state = replay.state_dict()
    storage = state.get("_storage")
    rows = storage.get("_storage") if isinstance(storage, dict) else None
    n = storage.get("_len") if isinstance(storage, dict) else None
    if not isinstance(rows, dict) or not isinstance(n, int) or not all(torch.is_tensor(t) for t in rows.values()):
        return state  # another storage type: saved as torchrl gives it
    # a shallow copy keeps the OrderedDict's _metadata (TensorDict's batch size), which loading needs
    trimmed = copy.copy(rows)
    for key, t in rows.items():
        trimmed[key] = t[:n].to("cpu", copy=True)  # one copy, also from a GPU learner's buffer
    storage["_storage"] = trimmed
    return {"compact_replay": True, "state": state}


def expand_replay_state(saved: dict, max_size: int, device: torch.device | None = None) -> dict:
    """Undo :func:`compact_replay_state` for a storage of ``max_size`` rows on ``device`` (default: where the saved
    rows are); a full state passes through."""
    if not saved.get("compact_replay"):
        return saved
    state = saved["state"]
    storage = state["_storage"]
    rows, n = storage["_storage"], storage["_len"]
    if n > max_size:
        raise ValueError(f"the saved replay holds {n} transitions, more than algo.buffer_size={max_size}")
    padded = copy.copy(rows)
    meta = getattr(rows, "_metadata", {}).get("")
    if meta is not None:  # the batch size of the storage being filled, in case it differs from the saved one
        padded._metadata = copy.deepcopy(rows._metadata)
        padded._metadata[""]["batch_size"] = torch.Size([max_size])
    for key, t in rows.items():
        padded[key] = full = torch.zeros((max_size, *t.shape[1:]), dtype=t.dtype, device=device or t.device)
        full[:n] = t
    return {**state, "_storage": {**storage, "_storage": padded}}


def resolve_resume(target: str | os.PathLike) -> tuple[Path, Path, dict]:
    """Map ``resume=`` (a run folder or a checkpoint file) to (run dir, checkpoint path, state)."""
    target = Path(target).expanduser()
    if target.is_dir():
        found = CheckpointManager(target).latest_good()
        if found is None:
            # a run killed before its first checkpoint has nothing to continue from: it starts over
            raise CheckpointError(f"resume={target}: no loadable checkpoint in {target / CKPT_DIR} (the run stopped "
                                  "before its first checkpoint, or every checkpoint is broken); start it again "
                                  "without resume=")
        path, state = found
        return target, path, state
    if not target.exists():
        raise CheckpointError(f"resume={target}: no such run folder or checkpoint file")
    run_dir = target.parent.parent if target.parent.name == CKPT_DIR else target.parent
    numbered = _PATTERN.match(target.name) is not None
    newer = [p for p in CheckpointManager(run_dir).list() if p.name > target.name] if numbered else []
    if newer:
        # resuming writes into the run's own folder: the newer checkpoints and the summary would be overwritten
        raise CheckpointError(f"resume={target} is older than {newer[-1].name} of the same run, which resuming it "
                              f"would overwrite: resume the run (resume={run_dir}), or copy {target.name} into an "
                              f"empty folder's {CKPT_DIR}/ and resume that")
    state = load_checkpoint(target)
    return run_dir, target, state


def restore_or_raise(load: Callable[[dict], None], resume: dict | None) -> None:
    """Load ``resume['state']`` with ``load``; a state that does not fit the built objects names its file."""
    if resume is None:
        return
    try:
        load(resume["state"])
    except (RuntimeError, KeyError, ValueError, TypeError) as exc:
        raise CheckpointError(f"checkpoint {resume['path']} does not match this config: {one_line(exc)}") from exc


def one_line(exc: BaseException, limit: int = 3) -> str:
    """The first ``limit`` lines of an exception's message joined into one (torch's state-dict errors list every
    mismatched tensor on its own line; the CLI prints a single line)."""
    lines = [" ".join(line.split()) for line in str(exc).splitlines() if line.strip()]
    more = f" (+{len(lines) - limit} more)" if len(lines) > limit else ""
    return "; ".join(lines[:limit]) + more
