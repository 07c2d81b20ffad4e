"""A resumed run continues its folder's logs rather than starting new ones: one wandb run id per run folder."""

from __future__ import annotations

import json

from nrnh_torchrl.core.run_logger import make_logger


def test_wandb_keeps_one_run_id_per_folder_across_resumes(tmp_path, monkeypatch):
    monkeypatch.setenv("WANDB_MODE", "offline")
    cfg = {"backend": "wandb", "mode": "offline", "project": "test"}
    first = make_logger(dict(cfg), tmp_path, "spherenav_sac_s1")
    first.log({"eval/success_rate": 0.5}, step=100)
    first.close()
    ids = json.loads((tmp_path / "wandb_run_id").read_text())
    again = make_logger(dict(cfg), tmp_path, "spherenav_sac_s1", resume_step=100)
    again.log({"eval/success_rate": 0.75}, step=200)
    again.close()
    assert json.loads((tmp_path / "wandb_run_id").read_text()) == ids
    runs = sorted(p.name for p in (tmp_path / "wandb").glob("offline-run-*"))
    # wandb names each process's offline folder after the run id (a "-1" suffix when the second starts in the
    # same second); `wandb sync` then uploads both into that one run
    assert len(runs) == 2 and all(ids["spherenav_sac_s1"] in name for name in runs)
    other = make_logger(dict(cfg), tmp_path, "eval_zero_shot")  # another experiment in the folder: its own id
    other.close()
    assert json.loads((tmp_path / "wandb_run_id").read_text()).keys() == {"spherenav_sac_s1", "eval_zero_shot"}
