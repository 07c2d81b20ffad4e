"""``python -m nrnh_torchrl.nrnh.ssl_gate``: the agreeing updates read back from A's history, per setting."""

from __future__ import annotations

from nrnh_torchrl.core.checkpoint import atomic_save
from nrnh_torchrl.nrnh.ssl_gate import agreements, main


def test_agreements_follow_the_plus_minus_step_rule():
    history = [0.0, 0.1, 0.2, 0.1, 0.0, 0.0, 0.1] + [round(0.2 + 0.1 * k, 10) for k in range(9)] + [1.0, 1.0, 0.9]
    got = agreements(history)
    assert got[:7] == [False, True, True, False, False, False, True]
    assert got[7:16] == [True] * 9 and got[16:18] == [True, True] and got[18] is False


def _run(root, name, args, history, converged):
    run = root / name
    (run / ".hydra").mkdir(parents=True)
    (run / ".hydra" / "overrides.yaml").write_text("".join(f"- {a}\n" for a in args))
    (run / "phases").mkdir()
    atomic_save({"format": 1, "result": {"level_history": history, "converged_at_step": converged,
                                         "stopped_by": "level"}},
                run / "phases" / "1_ssl.pt")


def test_the_report_groups_runs_by_what_differs(tmp_path, capsys):
    up = [round(0.1 * k, 10) for k in range(1, 11)] + [1.0] * 10
    _run(tmp_path, "0", ["phase=ssl", "seed=1", "x=a"], [0.0, 0.1, 0.0], None)
    _run(tmp_path, "1", ["phase=ssl", "seed=1", "x=b"], up, 40)
    assert main([str(tmp_path)]) == 0
    table = (tmp_path / "ssl_gate.md").read_text()
    assert "| x=a | 1 | 3 | 0.333 | 1 | 0.1 | not reached | level |" in table
    assert "| x=b | 1 | 20 | 1.000 | 20 | 1.0 | 40 | level |" in table
    assert "phase=ssl" not in table  # shared by every run
    assert main([str(tmp_path / "missing")]) == 2
