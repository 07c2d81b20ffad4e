"""CNN2 for the tri-fold run: a given ``models_dir``, a cached earlier training, or a fresh one (then cached).

The cache key is the env (its parameters and its layout's content, so an edited layout file retrains), the seed
and every perception setting, so a run never picks up weights trained differently;
``pipeline.perception.cnn2_in_loop=false`` skips perception and uses the simulator's ground truth.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
from collections.abc import Mapping
from pathlib import Path

from envs.car.layouts import load_layout
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.nrnh.perception.config import parse_perception

log = logging.getLogger(__name__)
CNN2_FILE = "cnn2.pt"


def perception_models(plain: Mapping) -> Path | None:
    """Path of the CNN2 weights the run uses, or None when CNN2 is not in the loop."""
    pc = plain["pipeline"]["perception"]
    if not pc["cnn2_in_loop"]:
        return None
    if pc.get("models_dir"):
        path = Path(pc["models_dir"]).expanduser() / CNN2_FILE
        if not path.is_file():
            raise ConfigError(f"pipeline.perception.models_dir={pc['models_dir']!r}: {path} does not exist")
        return path
    from nrnh_torchrl.nrnh.perception.job import run_perception

    env = plain["env"]
    settings = parse_perception(plain["perception"])
    layout = dataclasses.asdict(load_layout(env["params"]["layout"]))
    key = hashlib.sha256(json.dumps([env["name"], env["params"], layout, plain["perception"]], sort_keys=True,
                                    default=str).encode()).hexdigest()[:12]
    out = Path(pc["cache_dir"]).expanduser() / f"{env['name']}_s{settings.seed}_{key}"
    if (out / CNN2_FILE).is_file():
        log.info("perception: using cached CNN2 %s", out / CNN2_FILE)
        return out / CNN2_FILE
    log.info("perception: training CNN1/CNN2 into %s", out)
    run_perception(env["params"], settings, out, env["name"])
    return out / CNN2_FILE
