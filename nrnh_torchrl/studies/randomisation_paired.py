"""Agents trained with and without domain randomisation, on the robustness suite, paired episode by episode.

    python -m nrnh_torchrl.studies.randomisation_paired --with A1 A2 A3 --without B1 B2 B3 [--reference ID]
                                                        [--combined ID] [--out DIR]

Each folder is an ``evaluate.py suite=robustness`` output of one agent; the i-th ``--with`` and the i-th
``--without`` folder are the same training seed. The suite replays the same episodes for every agent and every
configuration (``same_episodes``), so the two agents of a seed meet the same episodes: per configuration the
report gives each arm's success pooled over seeds (Wilson interval), its retention (success over the arm's own
success on the unperturbed ``--reference`` configuration), and the episodes only one arm solved, summed over seeds,
with the exact McNemar p. Below the table it checks the three claims of the comparison on the ``--combined``
configuration: the randomised agents keep at least 0.9 of their unperturbed success, the others keep less (with a
drop measured on their own episodes, paired against the reference), and the randomised agents' unperturbed success
lies inside the others' interval. Writes ``randomisation_paired.md`` / ``.csv``.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from nrnh_torchrl.core.cli import report_or_exit
from nrnh_torchrl.core.errors import ConfigError
from nrnh_torchrl.evaluation.metrics import pooled_successes
from nrnh_torchrl.evaluation.paired import p_text, paired_counts
from nrnh_torchrl.evaluation.report import fmt, md_table, write_md_csv
from nrnh_torchrl.evaluation.stats import mcnemar_exact

RETENTION_TARGET = 0.9
ALPHA = 0.05  # a drop counts as measured below this exact McNemar p


def load_results(folder: Path) -> dict:
    path = Path(folder) / "results.json"
    if not path.is_file():
        raise ConfigError(f"{folder} holds no results.json; run evaluate.py suite=robustness checkpoint=... there")
    return json.loads(path.read_text())


def _configs(result: Mapping) -> dict[str, Mapping]:
    return {c["id"]: c for c in result["configurations"]}


def _successes(config: Mapping) -> list[bool]:
    return [e["outcome"] == "success" for e in config["episodes"]]


def paired_table(with_dirs: Sequence[Path], without_dirs: Sequence[Path], reference: str) -> list[dict]:
    """One row per configuration that every folder holds, in the suite's order."""
    if not with_dirs or len(with_dirs) != len(without_dirs):
        raise ConfigError(f"--with has {len(with_dirs)} folders and --without {len(without_dirs)}; give one of each "
                          "per training seed, in the same seed order")
    results = {"with": [load_results(d) for d in with_dirs], "without": [load_results(d) for d in without_dirs]}
    for k, (a, b) in enumerate(zip(results["with"], results["without"], strict=True)):
        if a.get("trained_env") != b.get("trained_env"):
            raise ConfigError(f"{with_dirs[k]} and {without_dirs[k]} are agents of different envs "
                              f"({a.get('trained_env')} against {b.get('trained_env')}); the suite runs each on its "
                              "own env, so they met different episodes")
        if a.get("agent_seed") != b.get("agent_seed"):
            raise ConfigError(f"{with_dirs[k]} and {without_dirs[k]} are agents of training seeds "
                              f"{a.get('agent_seed')} and {b.get('agent_seed')}; give --with and --without in the "
                              "same seed order")
    arms = {arm: [_configs(r) for r in runs] for arm, runs in results.items()}
    order = list(arms["with"][0])
    ids = [i for i in order if all(i in c for runs in arms.values() for c in runs)]
    if reference not in ids:
        raise ConfigError(f"--reference {reference} is not a configuration of every folder; shared: {', '.join(ids)}")
    for k, (a, b) in enumerate(zip(arms["with"], arms["without"], strict=True)):
        for cid in ids:
            if (a[cid]["seed"], a[cid]["n"]) != (b[cid]["seed"], b[cid]["n"]):
                raise ConfigError(f"{with_dirs[k]} and {without_dirs[k]} did not run the same episodes of {cid} "
                                  f"(seed, n: {a[cid]['seed']}, {a[cid]['n']} against {b[cid]['seed']}, "
                                  f"{b[cid]['n']}); evaluate both with the same suite, seed and episodes")
    ref = {arm: pooled_successes([c[reference] for c in runs]) for arm, runs in arms.items()}
    rows = []
    for cid in ids:
        row: dict = {"id": cid, "axis": arms["with"][0][cid].get("axis"), "value": arms["with"][0][cid].get("value")}
        for arm, runs in arms.items():
            k, n, lo, hi = pooled_successes([c[cid] for c in runs])
            row.update({f"{arm}_successes": k, f"{arm}_n": n, f"{arm}_sr": k / n, f"{arm}_lo": lo, f"{arm}_hi": hi,
                        f"{arm}_retention": (k / n) / (ref[arm][0] / ref[arm][1]) if ref[arm][0] else None,
                        f"{arm}_per_seed": [c[cid]["success_rate"] for c in runs]})
            # the arm's own agents on this configuration against the reference, episode by episode
            drops = [paired_counts(_successes(c[reference]), _successes(c[cid])) for c in runs]
            lost, gained = sum(d["only_a"] for d in drops), sum(d["only_b"] for d in drops)
            row.update({f"{arm}_lost": lost, f"{arm}_gained": gained, f"{arm}_drop_p": mcnemar_exact(lost, gained)})
        pairs = [paired_counts(_successes(a[cid]), _successes(b[cid]))
                 for a, b in zip(arms["with"], arms["without"], strict=True)]
        only_with, only_without = sum(p["only_a"] for p in pairs), sum(p["only_b"] for p in pairs)
        row.update({"only_with": only_with, "only_without": only_without, "p": mcnemar_exact(only_with, only_without)})
        rows.append(row)
    return rows


def claims(rows: Sequence[Mapping], reference: str, combined: str) -> list[str]:
    """The comparison's three claims, each as measured (met / not met)."""
    by_id = {r["id"]: r for r in rows}
    if combined not in by_id:
        raise ConfigError(f"--combined {combined} is not a configuration of every folder; shared: "
                          f"{', '.join(by_id)}")
    c, r = by_id[combined], by_id[reference]
    keep = c["with_retention"]
    falls = c["without_retention"]
    # "falls further": the unrandomised agents lose success on the combined configuration, measurably (their own
    # episodes against the reference, exact McNemar p < ALPHA), and keep less of it than the randomised ones
    drop_shown = c["without_lost"] > c["without_gained"] and c["without_drop_p"] < ALPHA
    further = keep is not None and falls is not None and falls < keep and drop_shown
    inside = r["without_lo"] <= r["with_sr"] <= r["without_hi"]
    return [
        f"- Randomised agents keep {fmt(keep, 3)} of their unperturbed success on {combined} (target ≥ "
        f"{RETENTION_TARGET}): **{'met' if keep is not None and keep >= RETENTION_TARGET else 'not met'}**.",
        f"- The agents trained without it keep {fmt(falls, 3)} (their own episodes, {reference} against "
        f"{combined}: {c['without_lost']} lost, {c['without_gained']} gained, exact McNemar p "
        f"{p_text(c['without_drop_p'])}): they fall **{'further' if further else 'no further'}** "
        f"(between the arms on {combined}: {c['only_with']} episodes solved only with randomisation, "
        f"{c['only_without']} only without, p {p_text(c['p'])}).",
        f"- Unperturbed ({reference}): randomised {fmt(r['with_sr'], 3)} against "
        f"{fmt(r['without_sr'], 3)} [{r['without_lo']:.3f}, {r['without_hi']:.3f}] without: "
        f"**{'inside' if inside else 'outside'}** that interval "
        f"({'no loss of skill' if inside else 'a measured change of skill'}; paired: {r['only_with']} / "
        f"{r['only_without']} episodes solved only with / only without, p {p_text(r['p'])}).",
    ]


def markdown(rows: Sequence[Mapping], with_dirs: Sequence[Path], without_dirs: Sequence[Path], reference: str,
             combined: str) -> str:
    header = ["Config", "Axis", "Value", "SR with [95 % CI]", "per seed", "SR without [95 % CI]", "per seed",
              "retention with", "retention without", "solved only with", "solved only without", "exact McNemar p"]
    body = [[r["id"], r["axis"] or "", "" if r["value"] is None else fmt(r["value"], 2),
             f"{fmt(r['with_sr'], 3)} [{r['with_lo']:.3f}, {r['with_hi']:.3f}]",
             " / ".join(fmt(x, 2) for x in r["with_per_seed"]),
             f"{fmt(r['without_sr'], 3)} [{r['without_lo']:.3f}, {r['without_hi']:.3f}]",
             " / ".join(fmt(x, 2) for x in r["without_per_seed"]),
             fmt(r["with_retention"], 3), fmt(r["without_retention"], 3), r["only_with"], r["only_without"],
             p_text(r["p"])] for r in rows]
    n_seeds = len(with_dirs)
    return "\n".join([
        "# Trained with and without domain randomisation, on the robustness suite", "",
        f"{n_seeds} training seeds per arm; success pooled over seeds ({rows[0]['with_n']} episodes per arm and "
        f"configuration), retention = success / the arm's own success on {reference}; the discordant episodes are "
        "summed over seeds (the two agents of a seed meet the same episodes). Every seed meets the same episodes, "
        "so the pooled intervals and p-values treat as independent what is partly shared between seeds: they are "
        "narrower than a seed-level analysis would give; the per-seed columns show the spread.", "",
        "With randomisation: " + ", ".join(f"`{Path(d).name}`" for d in with_dirs) + ". Without: "
        + ", ".join(f"`{Path(d).name}`" for d in without_dirs) + ".", "",
        *md_table(header, body), "", *claims(rows, reference, combined), "",
    ])


def csv_rows(rows: Sequence[Mapping]) -> list[dict]:
    return [{k: ("/".join(fmt(x, 3) for x in v) if isinstance(v, list) else v) for k, v in r.items()} for r in rows]


def report(with_dirs: Sequence[Path], without_dirs: Sequence[Path], reference: str = "RB-LN-0.00",
           combined: str = "RB-HW", out: Path | None = None) -> dict[str, Path]:
    rows = paired_table(with_dirs, without_dirs, reference)
    text = markdown(rows, with_dirs, without_dirs, reference, combined)
    return write_md_csv(Path(out) if out is not None else Path(with_dirs[0]).parent, "randomisation_paired", text,
                        csv_rows(rows))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--with", dest="with_dirs", type=Path, nargs="+", required=True,
                        help="robustness-suite folders of the agents trained with randomisation, in seed order")
    parser.add_argument("--without", dest="without_dirs", type=Path, nargs="+", required=True,
                        help="the same for the agents trained without it, same seed order")
    parser.add_argument("--reference", default="RB-LN-0.00", help="the unperturbed configuration")
    parser.add_argument("--combined", default="RB-HW", help="the configuration the claims are checked on")
    parser.add_argument("--out", type=Path, default=None, help="output folder (default: beside the first --with)")
    args = parser.parse_args(argv)
    return report_or_exit(lambda: report(args.with_dirs, args.without_dirs, args.reference, args.combined, args.out))


if __name__ == "__main__":
    sys.exit(main())
