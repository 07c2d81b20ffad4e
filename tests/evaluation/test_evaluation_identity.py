"""Kept results.json files are reused only for the evaluation that wrote them (evaluation/identity.py)."""

import copy
import functools
import json

import pytest
from omegaconf import OmegaConf

from nrnh_torchrl.evaluation.compose import evaluate_config
from nrnh_torchrl.evaluation.identity import evaluation_identity
from nrnh_torchrl.evaluation.suites import suite_settings
from nrnh_torchrl.spherenav.algo_selection import stale_results


@functools.cache
def _base(suite, checkpoint):
    return evaluate_config(suite, [f"checkpoint={checkpoint}", "episodes=5"])


def _config(tmp_path, suite="trained_env", *overrides):
    """evaluate.py's config with dotted ``overrides`` (composed once per suite: Hydra is slow)."""
    cfg = OmegaConf.merge(copy.deepcopy(_base(suite, str(tmp_path.parent / "ckpt_0000000300.pt"))),
                          OmegaConf.from_dotlist(list(overrides)))
    return OmegaConf.to_container(cfg, resolve=True)


def _write(tmp_path, cfg, legacy=False):
    """What suite_run writes, less the configurations; ``legacy``: a file from before the identity was kept."""
    result = {"episodes": 5, "seed": cfg["seed"], "checkpoint": cfg["checkpoint"],
              "settings": suite_settings(cfg["suite"])}
    if not legacy:
        result.update(identity=evaluation_identity(cfg), action_selection={"kind": "mean"}, env_params=None)
    path = tmp_path / "results.json"
    path.write_text(json.dumps(result))
    return path


@pytest.mark.parametrize("legacy", [False, True])
@pytest.mark.parametrize("suite, overrides, stale", [
    ("trained_env", [], False),
    # the plain policy ignores the critic-guided knobs
    ("trained_env", ["action_selection.candidates=4", "action_selection.seed=3"], False),
    ("trained_env", ["action_selection.kind=critic"], True),
    ("trained_env", ["env_params={max_steps: 20}"], True),
    ("trained_env", ["failures.freeze_radius=1.0"], True),
    ("trained_env", ["only=[TRAINED]"], True),
    ("trained_env", ["suite.seed_slot=3"], True),
    ("trained_env", ["episodes=6"], True),
    ("trained_env", ["seed=7"], True),
    ("warm_up", ["suite.gradient_steps=20"], True),
    ("warm_up", ["suite.replay_start=filled"], True),
])
def test_a_changed_evaluation_is_never_answered_from_kept_results(tmp_path, legacy, suite, overrides, stale):
    path = _write(tmp_path, _config(tmp_path, suite), legacy)
    assert stale_results(path, _config(tmp_path, suite, *overrides)) is stale


def test_a_missing_file_or_another_checkpoint_is_stale(tmp_path):
    cfg = _config(tmp_path)
    assert stale_results(tmp_path / "results.json", cfg)
    path = _write(tmp_path, cfg)
    other = dict(cfg, checkpoint=str(tmp_path / "ckpt_0000000600.pt"))
    assert stale_results(path, other) and not stale_results(path, cfg)
