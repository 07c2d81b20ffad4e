"""Config nodes as plain Python containers, safe for the caller to change."""

from __future__ import annotations

import copy
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf


def plain(cfg: Any) -> Any:
    """An OmegaConf node resolved into dicts and lists; anything else deep-copied, so no caller edits a shared one."""
    if isinstance(cfg, DictConfig | ListConfig):
        return OmegaConf.to_container(cfg, resolve=True)
    return copy.deepcopy(cfg)
