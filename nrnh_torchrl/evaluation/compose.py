"""``evaluate.py``'s config composed outside its Hydra app, for tools and benchmarks that run suites themselves."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from omegaconf import OmegaConf

CONF_DIR = Path(__file__).resolve().parents[2] / "conf"


def evaluate_config(suite: str, overrides: Sequence[str] = ()) -> dict:
    """The plain, resolved config ``python evaluate.py suite=<suite> <overrides>`` would run (``hydra`` removed)."""
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    args = [f"suite={suite}", *overrides]
    if GlobalHydra.instance().is_initialized():
        cfg = compose(config_name="evaluate", overrides=args)
    else:
        with initialize_config_dir(version_base="1.3", config_dir=str(CONF_DIR)):
            cfg = compose(config_name="evaluate", overrides=args)
    plain = OmegaConf.to_container(cfg, resolve=False)
    plain.pop("hydra", None)  # its interpolations need a running Hydra app
    return OmegaConf.to_container(OmegaConf.create(plain), resolve=True)
