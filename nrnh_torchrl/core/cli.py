"""Shared entry-point behaviour of ``train.py``, ``evaluate.py`` and the report tools: user errors become one line
and exit 2."""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

from omegaconf import DictConfig

from nrnh_torchrl.core.errors import CheckpointError, ConfigError


def run_or_exit(job: Callable[[DictConfig], object], cfg: DictConfig) -> None:
    """Run ``job(cfg)``; a ConfigError or CheckpointError prints ``error: <message>`` and exits with status 2,
    removing the run folder Hydra made for it when the refused job left nothing in it but Hydra's own files."""
    try:
        job(cfg)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        _remove_if_only_hydra_files()
        sys.exit(2)


def _remove_if_only_hydra_files() -> None:
    try:
        from hydra.core.hydra_config import HydraConfig

        run_dir = Path(HydraConfig.get().runtime.output_dir)
    except ValueError:  # not under Hydra
        return
    if HydraConfig.get().output_subdir is None:  # a resume writing into its run's own folder: never remove it
        return
    hydra_own = {".hydra", f"{HydraConfig.get().job.name}.log"}
    if run_dir.is_dir() and {p.name for p in run_dir.iterdir()} <= hydra_own:
        import logging
        import shutil

        logging.shutdown()  # the job's log file is open
        shutil.rmtree(run_dir, ignore_errors=True)
        with contextlib.suppress(OSError):  # the date folder, when this was its only run
            run_dir.parent.rmdir()


def refuse_occupied_run_dir_argv(argv: list[str]) -> None:
    """Before Hydra starts (it writes ``.hydra/`` into the run folder first): a fresh single run whose
    ``hydra.run.dir=`` already holds another run stops in one line, exit 2, with that run's files untouched."""
    from nrnh_torchrl.core.run_logger import refuse_occupied_run_dir

    if any(a in ("-m", "--multirun") for a in argv) or any(a.startswith(("resume=", "+resume=")) for a in argv):
        return
    for arg in argv:
        if arg.startswith("hydra.run.dir="):
            folder = Path(arg.split("=", 1)[1]).expanduser()
            if folder.is_dir():
                try:
                    refuse_occupied_run_dir(folder)
                except ConfigError as exc:
                    print(f"error: {exc}", file=sys.stderr, flush=True)
                    sys.exit(2)


def resume_in_place_argv(argv: list[str]) -> list[str]:
    """``resume=<run>`` without ``hydra.run.dir=``: Hydra would make a second, dated folder for the resumed
    process and send its log there. Point Hydra at the run's own folder instead, with no ``.hydra/`` of its own
    (the run's composed config stays the one it started with), so the log continues in ``<run>/train.log``."""
    resume = [a.split("=", 1)[1] for a in argv if a.startswith(("resume=", "+resume="))]
    if not resume or not resume[-1] or any(a.startswith("hydra.run.dir=") for a in argv) or \
            any(a in ("-m", "--multirun") for a in argv):
        return argv
    target = Path(resume[-1]).expanduser()
    run_dir = target if target.is_dir() else target.parent.parent if target.parent.name == "checkpoints" else None
    if run_dir is None or not run_dir.is_dir():
        return argv  # the job's own check says what is wrong with it
    return [*argv, f"hydra.run.dir={run_dir}", "hydra.output_subdir=null"]


def report_or_exit(make: Callable[[], Mapping[str, Path]]) -> int:
    """Run a report tool's ``make()`` and print the markdown it wrote; 2 with ``error: <message>`` on a user error."""
    try:
        paths = make()
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        return 2
    print(paths["markdown"].read_text(), flush=True)
    return 0


def add_suite_tool_arguments(parser: argparse.ArgumentParser, out_default: str) -> None:
    """The options every tool that runs evaluate.py suites over training runs shares."""
    parser.add_argument("--workers", default="auto", help="evaluation processes (auto = cores)")
    parser.add_argument("--force", action="store_true", help="evaluate again even where results exist")
    parser.add_argument("--out", type=Path, default=None, help=f"output folder (default: {out_default})")
    parser.add_argument("overrides", nargs="*", help="further evaluate.py overrides, e.g. env_params={max_steps:600}")
