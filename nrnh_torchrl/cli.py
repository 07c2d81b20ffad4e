"""Shared entry-point behaviour of ``train.py`` and ``evaluate.py``: user errors become one line and exit 2."""

from __future__ import annotations

import sys
from collections.abc import Callable

from omegaconf import DictConfig

from nrnh_torchrl.errors import CheckpointError, ConfigError


def run_or_exit(job: Callable[[DictConfig], object], cfg: DictConfig) -> None:
    """Run ``job(cfg)``; a ConfigError or CheckpointError prints ``error: <message>`` and exits with status 2."""
    try:
        job(cfg)
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr, flush=True)
        sys.exit(2)
