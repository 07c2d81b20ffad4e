"""A Hydra multirun sweep over a reward weight writes one complete run folder per job."""

import json

import yaml

from tests.conftest import TINY, run_train_subprocess


def test_multirun_reward_weight_sweep(tmp_path):
    args = ["-m", "reward.terms.safety.weight=0,8", "seed=3", "env=spherenav_stage1", "reward=spherenav_curriculum"]
    args += [a for a in TINY if not a.startswith("logger")] + ["logger=none", "train.total_frames=100",
                                                              "train.init_random_frames=50"]
    proc = run_train_subprocess(args, cwd=tmp_path, timeout=400)
    assert proc.returncode == 0, proc.stderr[-3000:]
    summaries = sorted((tmp_path / "outputs" / "multirun").rglob("summary.json"))
    assert len(summaries) == 2
    weights = set()
    for path in summaries:
        summary = json.loads(path.read_text())
        assert summary["frames"] == 100 and summary["seed"] == 3
        cfg = yaml.safe_load((path.parent / ".hydra" / "config.yaml").read_text())
        weights.add(cfg["reward"]["terms"]["safety"]["weight"])
    assert weights == {0, 8}
