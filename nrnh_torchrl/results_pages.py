"""Summary tables of the results pages, rebuilt from the artefacts kept in the repository.

It also rebuilds the shipped agents' table of ``docs/zoo.md`` from ``zoo/manifest.json``.

Each ``docs/results/<page>.rows.yaml`` lists one row per reproduced table or figure: the paper's value, where our
number lives (a cell of a markdown table, a CSV row or a JSON key of a file under ``docs/``), n, the command and the
detailed section. ``python -m nrnh_torchrl.results_pages`` writes each table between the page's
``<!-- BEGIN GENERATED: summary -->`` / ``<!-- END GENERATED: summary -->`` markers (``readme.rows.yaml`` fills
``README.md``); ``--check`` only compares, and exits 1 naming every page whose table and artefacts disagree.

The verdict is *level* when the paper's value lies inside our 95 % interval, *above* / *below* when the whole
interval is above / below it, and "—" where the artefact holds no interval.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import yaml

from envs.sim.wilson import wilson_interval

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
BEGIN, END = "<!-- BEGIN GENERATED: summary -->", "<!-- END GENERATED: summary -->"
ZOO_BEGIN, ZOO_END = "<!-- BEGIN GENERATED: zoo -->", "<!-- END GENERATED: zoo -->"
HEADER = ("| item | paper | ours | n | 95 % interval | verdict | command | details |\n"
          "|---|---|---|---|---|---|---|---|")
_INTERVAL = re.compile(r"\[\s*(-?[\d.]+)\s*,\s*(-?[\d.]+)\s*\]")
_COUNT = re.compile(r"^\s*(\d+)\s*/\s*(\d+)")
_NUMBER = re.compile(r"-?\d+(?:\.\d+)?")
_N_NOTE = re.compile(r"\(\s*n\s*=\s*(\d+)\s*\)")


class ArtefactError(ValueError):
    """A row names a file, table, row or column that its artefact does not have."""


def md_tables(text: str) -> list[list[dict[str, str]]]:
    """Every pipe table of a markdown text, as a list of {header: cell} rows."""
    blocks: list[list[str]] = [[]]
    for line in text.splitlines():
        if line.strip().startswith("|"):
            blocks[-1].append(line.strip())
        elif blocks[-1]:
            blocks.append([])
    tables = []
    for block in (b for b in blocks if len(b) >= 2):
        cells = [[c.strip() for c in line.strip("|").split("|")] for line in block]
        tables.append([dict(zip(cells[0], row, strict=False)) for row in cells[2:]])
    return tables


def _rows(src: Mapping, path: Path) -> list[Mapping[str, str]]:
    if src["format"] == "md_table":
        tables = md_tables(path.read_text())
        index = int(src.get("table", 0))
        if index >= len(tables):
            raise ArtefactError(f"{path.name} has {len(tables)} tables; the row asks for table {index}")
        return tables[index]
    if src["format"] == "csv":
        with open(path, newline="") as fh:
            return list(csv.DictReader(fh))
    raise ArtefactError(f"source.format={src['format']!r} is invalid; allowed: md_table, csv, json")


@dataclass(frozen=True)
class Cell:
    """Our number as the artefact prints it, with the interval and n found in it or beside it."""

    text: str
    interval: tuple[float, float] | None
    n: str | None


def _pooled(src: Mapping, rows: Sequence[Mapping[str, str]]) -> Cell:
    """Successes pooled over every matching row (``pool: {rate: <column>, n: <column>}``), with a Wilson interval."""
    rate_col, n_col = src["pool"]["rate"], src["pool"]["n"]
    k = n = 0
    for row in rows:
        rn, ni = float(row[rate_col]) * int(row[n_col]), int(row[n_col])
        if abs(rn - round(rn)) > 1e-6:
            raise ArtefactError(f"{src['file']}: {rate_col} x {n_col} = {rn} is not a whole number of episodes")
        k, n = k + round(rn), n + ni
    if n == 0:
        raise ArtefactError(f"{src['file']}: no rows match {dict(src['row'])}")
    lo, hi = wilson_interval(k, n)
    return Cell(f"{k / n:.3f} ({k}/{n}, {len(rows)} runs)", (lo, hi), str(n))


def read_cell(src: Mapping, docs: Path = DOCS, n_column: str | None = None) -> Cell:
    """The cell a row's ``source`` names (ArtefactError when the artefact does not have it)."""
    path = docs / src["file"]
    if not path.is_file():
        raise ArtefactError(f"{src['file']} does not exist under {docs.name}/")
    if src["format"] == "json":
        value = json.loads(path.read_text())
        for key in str(src["key"]).split("."):
            try:
                value = value[int(key)] if isinstance(value, list) else value[key]
            except (KeyError, IndexError, ValueError) as exc:
                raise ArtefactError(f"{src['file']} has no key {src['key']!r}") from exc
        return Cell(_fmt(value), None, None)
    hits = [r for r in _rows(src, path) if all(r.get(k) == str(v) for k, v in src["row"].items())]
    if src.get("pool"):
        return _pooled(src, hits)
    if len(hits) != 1:
        raise ArtefactError(f"{src['file']}: {len(hits)} rows match {dict(src['row'])} (need exactly one)")
    row = hits[0]
    if src["column"] not in row:
        raise ArtefactError(f"{src['file']} has no column {src['column']!r}; it has: {', '.join(row)}")
    text = row[src["column"]]
    n_column = src.get("n_column", n_column)
    interval = None
    if src.get("interval"):
        lo, hi = (float(row[c]) for c in src["interval"])
        interval = (lo, hi)
    elif m := _INTERVAL.search(text):
        interval = (float(m.group(1)), float(m.group(2)))
    n = row.get(n_column) if n_column else None
    if n is None and (c := _COUNT.match(text)):
        n = c.group(2)
    if n is None and (c := _N_NOTE.search(text)):
        n = c.group(1)
    return Cell(text, interval, n)


def _fmt(value: object) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def verdict(paper: float | None, interval: tuple[float, float] | None) -> str:
    if paper is None or interval is None:
        return "—"
    lo, hi = interval
    return "level" if lo <= paper <= hi else ("above" if paper < lo else "below")


def table(spec: Mapping, docs: Path = DOCS, link_prefix: str = "") -> str:
    """The summary table of one rows spec."""
    lines = [HEADER]
    for r in spec["rows"]:
        paper = r.get("paper_text", "—" if r.get("paper") is None else _fmt(r["paper"]))
        link = f"[details]({link_prefix}{r['section']})"
        command = f"`{r['command']}`"
        src = r.get("source")
        if not src:
            lines.append(f"| {r['item']} | {paper} | {r['note']} | {r.get('n', '—')} | — | — | {command} | {link} |")
            continue
        cell = read_cell(src, docs, r.get("n_column"))
        ours = _N_NOTE.sub("", _INTERVAL.sub("", cell.text)).strip()
        if src.get("interval") is None and cell.interval is None and not _NUMBER.search(ours):
            raise ArtefactError(f"{src['file']}: cell {cell.text!r} holds no number")
        printed = _INTERVAL.search(cell.text)
        interval = printed.group(0) if printed else (
            "—" if cell.interval is None else f"[{cell.interval[0]:.3f}, {cell.interval[1]:.3f}]")
        n = r.get("n") or cell.n or "—"
        lines.append(f"| {r['item']} | {paper} | {ours} | {n} | {interval} | {verdict(r.get('paper'), cell.interval)} "
                     f"| {command} | {link} |")
    return "\n".join(lines)


def pages(docs: Path = DOCS) -> list[tuple[Path, Path, str]]:
    """(rows spec, page it fills, link prefix of its sections) for every spec under ``docs/results``."""
    out = []
    for spec in sorted((docs / "results").glob("*.rows.yaml")):
        stem = spec.name[: -len(".rows.yaml")]
        if stem == "readme":
            out.append((spec, docs.parent / "README.md", ""))
        else:
            out.append((spec, docs / "results" / f"{stem}.md", ""))
    return out


def _replace_block(text: str, begin: str, end: str, body: str, name: str) -> str:
    if begin not in text or end not in text:
        raise ArtefactError(f"{name} has no {begin} ... {end} markers")
    start, stop = text.index(begin) + len(begin), text.index(end)
    return text[:start] + "\n" + body + "\n" + text[stop:]


def regenerate(page: Path, spec: Path, docs: Path = DOCS, link_prefix: str = "") -> tuple[str, str]:
    """(current text, text with the generated table) of ``page``."""
    text = page.read_text()
    return text, _replace_block(text, BEGIN, END, table(yaml.safe_load(spec.read_text()), docs, link_prefix), page.name)


def zoo_table(manifest: Mapping) -> str:
    """One row per shipped agent, from ``zoo/manifest.json``."""
    lines = ["| agent | work | kind | trained on | frames | seed | success [95 % Wilson] (n) | trained by |",
             "|---|---|---|---|---|---|---|---|"]
    for name, rec in sorted(manifest["agents"].items()):
        ev = rec["evaluation"]
        lo, hi = ev["success_ci"]
        lines.append(f"| `zoo:{name}` | {rec['work']} | {rec['kind']} | {rec['env']} | {rec['frames']} | {rec['seed']} "
                     f"| {ev['success_rate']:.3f} [{lo:.3f}, {hi:.3f}] ({ev['n']}) | `{rec['command']}` |")
    return "\n".join(lines)


def regenerate_zoo(page: Path, manifest: Path) -> tuple[str, str]:
    text = page.read_text()
    body = zoo_table(json.loads(manifest.read_text()))
    return text, _replace_block(text, ZOO_BEGIN, ZOO_END, body, page.name)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m nrnh_torchrl.results_pages", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare only; exit 1 if a page's table is stale")
    args = parser.parse_args(argv)
    stale = []
    try:
        todo = [(page, partial(regenerate, page, spec, link_prefix=prefix)) for spec, page, prefix in pages()]
        todo.append((DOCS / "zoo.md", partial(regenerate_zoo, DOCS / "zoo.md", ROOT / "zoo" / "manifest.json")))
        for page, rebuild in todo:
            old, new = rebuild()
            if old != new:
                stale.append(page.relative_to(ROOT))
                if not args.check:
                    page.write_text(new)
    except ArtefactError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.check and stale:
        print("stale summary tables (run python -m nrnh_torchrl.results_pages): "
              + ", ".join(map(str, stale)), file=sys.stderr)
        return 1
    for path in stale:
        print(f"rewrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
