"""``python -m nrnh_torchrl.zoo list | check [NAME ...] | evaluate NAME | add NAME --run DIR ...``.

``list`` prints every shipped agent with its measured success; ``check`` verifies each entry's files and replays
the first episodes of its recorded evaluation (the CI test runs it); ``evaluate`` runs an entry on more episodes;
``add`` packs a finished run into ``zoo/`` and records its evaluation.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from nrnh_torchrl.core.errors import CheckpointError, ConfigError
from nrnh_torchrl.zoo.agents import add_entry, check_entry, evaluate_agent, load_entry
from nrnh_torchrl.zoo.manifest import KINDS, entries, entry


def _list() -> int:
    for name, e in sorted(entries().items()):
        ev = e.record["evaluation"]
        lo, hi = ev["success_ci"]
        print(f"{name:<34} {e.record.get('work', ''):<10} {e.kind:<10} frames {e.record['frames']:>8}  "
              f"success {ev['success_rate']:.3f} [{lo:.3f}, {hi:.3f}] (n = {ev['n']}, {e.record['env']})")
    return 0


def _check(names: Sequence[str], episodes: int) -> int:
    chosen = [entry(n) for n in names] if names else list(entries().values())
    bad = 0
    for e in chosen:
        r = check_entry(e, episodes)
        bad += not r["ok"]
        print(f"{'ok  ' if r['ok'] else 'FAIL'} {r['name']:<34} {r['successes']}/{r['n']} successes, band "
              f"[{r['band'][0]:.3f}, {r['band'][1]:.3f}] around recorded {r['recorded']:.3f}; "
              f"{r['same_outcomes']}/{r['n']} outcomes as recorded")
    return 1 if bad else 0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m nrnh_torchrl.zoo", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    sub.add_parser("list")
    c = sub.add_parser("check")
    c.add_argument("names", nargs="*")
    c.add_argument("--episodes", type=int, default=10)
    ev = sub.add_parser("evaluate")
    ev.add_argument("name")
    ev.add_argument("--episodes", type=int, default=200)
    a = sub.add_parser("add")
    a.add_argument("name")
    a.add_argument("--run", type=Path, required=True, help="finished run folder (or checkpoint file) to pack")
    a.add_argument("--kind", choices=KINDS, required=True)
    a.add_argument("--work", required=True, choices=("spherenav", "nrnh-ar", "ur3"))
    a.add_argument("--description", required=True)
    a.add_argument("--command", help="the exact training command (default: from the run's .hydra/overrides.yaml)")
    a.add_argument("--episodes", type=int, default=200)
    a.add_argument("--keep-optimizers", action="store_true", help="keep what fine-tuning needs (warm-up suite)")
    a.add_argument("--cnn-dir", type=Path, help="tri-fold agents: the perception folder with cnn1.pt, cnn2.pt")
    a.add_argument("--trained-at-commit", help="the commit of the code that trained it (default: HEAD)")
    a.add_argument("--eval-env", type=Path, help="JSON env config to evaluate on instead of the training env")
    args = parser.parse_args(argv)
    try:
        if args.cmd == "list":
            return _list()
        if args.cmd == "check":
            return _check(args.names, args.episodes)
        if args.cmd == "evaluate":
            e = entry(args.name)
            state, path, cnn2 = load_entry(e)
            res = evaluate_agent(e.kind, state, path, args.episodes, int(e.record["evaluation"]["seed"]), cnn2,
                                 e.record.get("eval_env"))
            print(json.dumps(res, indent=1))
            return 0
        env_cfg = json.loads(args.eval_env.read_text()) if args.eval_env else None
        record = {"work": args.work, "description": args.description, "command": args.command}
        if env_cfg is not None:
            record["eval_env"] = env_cfg
        res = add_entry(args.name, args.run, args.kind, record, args.episodes, args.keep_optimizers, args.cnn_dir,
                        env_cfg, trained_at=args.trained_at_commit)
        print(json.dumps(res["evaluation"], indent=1))
        return 0
    except (ConfigError, CheckpointError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
