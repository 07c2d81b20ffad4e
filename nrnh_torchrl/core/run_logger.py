"""Metric logging through torchrl's loggers (wandb offline by default, CSV, TensorBoard, or none).

torchrl's CSVLogger crashes on ``None`` and NaN pollutes dashboards, so values that are missing or not
finite are dropped here, at one place, before any backend sees them.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from torchrl.record.loggers import Logger

from nrnh_torchrl.core.errors import ConfigError

BACKENDS = ("wandb", "csv", "tensorboard", "none")


class MetricLogger:
    """Thin front over a torchrl Logger that filters values and remembers the last of each."""

    def __init__(self, backend: Logger | None) -> None:
        self.backend = backend
        self.last: dict[str, float] = {}

    def log(self, metrics: Mapping[str, object], step: int) -> None:
        for key, value in metrics.items():
            if value is None or isinstance(value, bool | str):
                continue
            value = float(value)
            if not math.isfinite(value):
                continue
            self.last[key] = value
            if self.backend is not None:
                self.backend.log_scalar(key, value, step=step)

    def close(self) -> None:
        experiment = getattr(self.backend, "experiment", None)
        finish = getattr(experiment, "finish", None)
        if callable(finish):
            finish()


def sweep_group() -> str | None:
    """The wandb group of a Hydra multirun job: its sweep folder's last two parts (``<date>_<time>`` by default).

    Every job of one ``-m`` sweep, on any launcher, gets the same name; None outside a multirun.
    """
    try:
        from hydra.core.hydra_config import HydraConfig
        from hydra.types import RunMode

        hydra_cfg = HydraConfig.get()
    except (ImportError, ValueError):  # not inside a Hydra app
        return None
    if hydra_cfg.mode != RunMode.MULTIRUN:
        return None
    return "_".join(Path(str(hydra_cfg.sweep.dir)).parts[-2:])


def make_logger(logger_cfg: Mapping, run_dir: Path, exp_name: str, resume_step: int | None = None) -> MetricLogger:
    """Build the configured backend; wandb runs offline unless ``logger.mode=online``.

    wandb's group is ``logger.group``, or in a multirun the sweep's :func:`sweep_group`, so that one sweep's runs
    sit together in the wandb UI; the derived group is written into ``logger_cfg`` (see below).

    ``resume_step`` (a resumed run: the frames of the checkpoint it starts from): TensorBoard is told to drop what
    the killed process logged after that step (a ``SessionLog.START`` purge event, TensorBoard's own mechanism for
    restarted jobs), so each step shows once; wandb continues the folder's run (one run id per folder, in
    ``<run dir>/wandb_run_id``) instead of starting a second one.
    """
    backend = logger_cfg.get("backend", "none")
    if backend not in BACKENDS:
        raise ConfigError(f"logger.backend={backend!r} is not known; allowed: {', '.join(BACKENDS)}")
    if backend == "none":
        return MetricLogger(None)
    if backend == "csv":
        from torchrl.record.loggers import CSVLogger

        return MetricLogger(CSVLogger(exp_name=exp_name, log_dir=str(run_dir / "logs")))
    if backend == "tensorboard":
        from torchrl.record.loggers import TensorboardLogger

        board = TensorboardLogger(exp_name=exp_name, log_dir=str(run_dir / "logs"))
        if resume_step is not None:
            purge_after(board.experiment, resume_step)
        return MetricLogger(board)
    from torchrl.record.loggers import WandbLogger

    mode = logger_cfg.get("mode", "offline")
    if mode not in ("offline", "online", "disabled"):
        raise ConfigError(f"logger.mode={mode!r} is not known; allowed: offline, online, disabled")
    group = logger_cfg.get("group") or sweep_group()
    if group is not None and isinstance(logger_cfg, dict):  # the plain config of a run
        # kept in the run's config, which checkpoints carry, so that a resumed run joins the same group
        logger_cfg["group"] = str(group)
    os.environ.setdefault("WANDB_SILENT", "true")
    return MetricLogger(
        WandbLogger(
            exp_name=exp_name,
            id=_wandb_run_id(run_dir, exp_name),
            resume="allow",
            offline=mode == "offline",
            save_dir=str(run_dir),
            project=logger_cfg.get("project", "nrnh-torchrl"),
            group=None if group is None else str(group),
            mode=mode,
            log_env_packages=False,
        )
    )


def purge_after(writer: object, step: int) -> None:
    """Make TensorBoard discard the events of earlier files logged after ``step`` (a resumed run logs them again)."""
    from tensorboard.compat.proto.event_pb2 import Event, SessionLog

    writer.file_writer.add_event(Event(step=step + 1, session_log=SessionLog(status=SessionLog.START)))
    writer.flush()


def _wandb_run_id(run_dir: Path, exp_name: str) -> str:
    """The wandb run id of one run folder and experiment, made on first use and kept for resumes."""
    import secrets

    path = Path(run_dir) / "wandb_run_id"
    ids = json.loads(path.read_text()) if path.is_file() else {}
    if exp_name not in ids:
        ids[exp_name] = secrets.token_hex(4)
        Path(run_dir).mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text(json.dumps(ids, indent=1) + "\n")
        os.replace(tmp, path)
    return ids[exp_name]


def trim_csv_logs(run_dir: Path, frames: int) -> int:
    """Cut every CSV scalar log of a run back to the rows at or before ``frames`` (the checkpoint a resume starts
    from): the killed process logged past it, and the resumed one logs those steps again, so without this a step
    would appear twice. Returns the number of rows removed. TensorBoard's files are append-only: :func:`purge_after`
    hides the same rows there."""
    removed = 0
    for path in Path(run_dir).glob("logs/*/scalars/**/*.csv"):
        lines = path.read_text().splitlines()
        kept = [line for line in lines if line and _csv_step(line) <= frames]
        if len(kept) != len(lines):
            removed += len(lines) - len(kept)
            tmp = path.with_name(path.name + ".tmp")
            tmp.write_text("".join(f"{line}\n" for line in kept))
            os.replace(tmp, path)
    return removed


def _csv_step(line: str) -> float:
    try:
        return float(line.split(",", 1)[0])
    except ValueError:  # a header or a torn last line
        return math.inf


def exp_name(plain: dict) -> str:
    """The logger's experiment name of one run: ``<env>_<algo>_s<seed>``."""
    return f"{plain['env']['name']}_{plain['algo']['name']}_s{plain['seed']}"


def hydra_run_dir() -> Path:
    """The Hydra run folder of this job, or ./outputs/manual outside Hydra."""
    try:
        from hydra.core.hydra_config import HydraConfig

        return Path(HydraConfig.get().runtime.output_dir)
    except ValueError:
        path = Path("outputs/manual")
        path.mkdir(parents=True, exist_ok=True)
        return path


LOCK_FILE = ".lock"
# what a finished or interrupted run leaves in its folder (Hydra's own .hydra/ and the log do not count)
RUN_ARTEFACTS = ("summary.json", "checkpoints/ckpt_*.pt", "phases/*.pt", "trifold_config.json", "curriculum_state.json",
                 "*/checkpoints/ckpt_*.pt")


def refuse_occupied_run_dir(run_dir: Path) -> None:
    """A run folder belongs to one run: a fresh run into a folder that holds another run's artefacts would mix
    their checkpoints, summary and config, so it stops in one line naming the way out."""
    run_dir = Path(run_dir)
    found = sorted({str(p.relative_to(run_dir)) for pattern in RUN_ARTEFACTS for p in run_dir.glob(pattern)})
    if found:
        more = f" (+{len(found) - 2} more)" if len(found) > 2 else ""
        raise ConfigError(f"run folder {run_dir} already holds a run ({', '.join(found[:2])}{more}): continue it with "
                          f"resume={run_dir}, or give this run another folder (hydra.run.dir=...)")


@contextmanager
def run_lock(run_dir: Path) -> Iterator[None]:
    """Hold ``<run dir>/.lock`` for the life of a run, so that two processes never write one folder (two resumes
    at once would log every row twice). An OS lock (``flock``): a killed process's lock goes with it, so no stale
    lock is ever left to clear by hand."""
    run_dir = Path(run_dir)
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
        fh = open(run_dir / LOCK_FILE, "a+")  # noqa: SIM115  (held open for the whole run)
    except OSError as exc:  # checked before any simulator starts, not at the first checkpoint
        raise ConfigError(f"run folder {run_dir} is not writable ({exc.strerror or exc}); give the run a folder it "
                          "can write (hydra.run.dir=...)") from exc
    try:
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.seek(0)
            lines = fh.read().split()
            holder = " ".join(lines[-2:]) if lines else "another process"
            raise ConfigError(f"run folder {run_dir} is in use by {holder}: wait for it to finish, or give this "
                              "run another folder") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"process {os.getpid()}\n")
        fh.flush()
        yield
    finally:
        fh.close()
