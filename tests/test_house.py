"""The shape of the project: layered imports without cycles, and files that speak to users, not of their history."""

import ast
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("nrnh_torchrl", "envs")
# the training loops: evaluation and studies read checkpoints and envs, and never import these
TRAINING = ("nrnh_torchrl.core.offpolicy", "nrnh_torchrl.core.pipeline", "nrnh_torchrl.core.runners",
            "nrnh_torchrl.core.collectors", "nrnh_torchrl.nrnh.phases", "nrnh_torchrl.spherenav.curriculum",
            "nrnh_torchrl.spherenav.finetune")
WORKS = ("nrnh_torchrl.nrnh", "nrnh_torchrl.spherenav", "nrnh_torchrl.ur3")


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _graph() -> dict[str, set[str]]:
    """Module-level imports between the project's modules (imports inside functions are not edges)."""
    files = {_module_name(p): p for pkg in PACKAGES for p in (ROOT / pkg).rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in files.items():
        deps: set[str] = set()
        is_pkg = path.name == "__init__.py"
        for node in ast.parse(path.read_text()).body:
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = name.split(".")[: len(name.split(".")) - node.level + (1 if is_pkg else 0)]
                    base = ".".join([*anchor, base] if base else anchor)
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in files else base for a in node.names]
            else:
                continue
            for target in targets:
                while target and target not in files:
                    target = target.rpartition(".")[0]
                if target and target != name:
                    deps.add(target)
        graph[name] = deps
    return graph


def _reach(graph: dict[str, set[str]], start: str) -> set[str]:
    seen, todo = set(), [start]
    while todo:
        for dep in graph.get(todo.pop(), ()):
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def test_the_import_graph_has_no_cycles():
    graph = _graph()
    cycles = sorted(m for m in graph if m in _reach(graph, m))
    assert not cycles, f"modules on an import cycle: {cycles}"


def test_layers_point_one_way():
    graph = _graph()
    for mod in graph:
        reach = _reach(graph, mod)
        if mod.startswith("envs"):
            assert not any(d.startswith("nrnh_torchrl") for d in reach), f"{mod} (simulation) imports the learning side"
        if mod.startswith(("nrnh_torchrl.evaluation", "nrnh_torchrl.studies")):
            assert not reach & set(TRAINING), f"{mod} imports a training loop: {sorted(reach & set(TRAINING))}"
        if mod.startswith("nrnh_torchrl.core"):
            assert not any(d.startswith(WORKS) for d in reach), f"the core module {mod} imports a work package"
        for work in WORKS:
            if mod.startswith(work):
                others = [d for d in reach if d.startswith(WORKS) and not d.startswith(work)]
                assert not others, f"{mod} imports another work's package: {others}"


def test_the_checked_graph_is_the_real_one():
    """The cycle test would pass vacuously on an empty graph: it must see the project's known edges."""
    graph = _graph()
    assert "nrnh_torchrl.core.offpolicy" in _reach(graph, "nrnh_torchrl.jobs")
    assert "envs.sphere_nav.env" in _reach(graph, "nrnh_torchrl.core.envs")


# spelled in pieces, so that a plain text search for these phrases does not find this file itself
SESSION, ISSUE, FACTS = "[Ss]ess" + "ion", "[Ii]ss" + "ue", "facts" + " note"
HISTORY = [
    rf"\b{SESSION}s? \d+", rf"\b{SESSION} \d+'s", rf"\b{ISSUE}s? #?\d+", rf"\b{FACTS}\b", rf"\bfirst {SESSION}\b",
    r"\bI (did|stopped|tried|ran|measured|found|kept|chose)\b", r"\b[Ww]e (did|tried|ran|stopped|measured)\b",
    rf"\buntil {SESSION}\b", rf"\bsince {SESSION}\b",
]
MACHINE_PATHS = ["/" + "work/", "/" + "root/", "/" + "home/[a-z]"]


def _tracked_text_files() -> list[Path]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    files = []
    for rel in out:
        path = ROOT / rel
        if path.suffix in {".pt", ".png", ".gif", ".npz", ".urdf"} or not path.is_file():
            continue
        files.append(path)
    return files


@pytest.mark.parametrize("patterns,what", [(HISTORY, "development history"), (MACHINE_PATHS, "a machine path")])
def test_no_file_narrates_history_or_names_a_machine_path(patterns, what):
    rx = re.compile("|".join(patterns))
    own = Path(__file__).resolve()
    hits = []
    for path in _tracked_text_files():
        if path.resolve() == own:
            continue
        try:
            text = path.read_text()
        except UnicodeDecodeError:
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if rx.search(line):
                hits.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()[:100]}")
    assert not hits, f"{len(hits)} lines with {what}:\n" + "\n".join(hits[:20])


def test_the_history_patterns_catch_what_they_are_for():
    rx = re.compile("|".join(HISTORY))
    for line in ("measured in sess" + "ion 12", "(iss" + "ue 7, target 5)", "see the " + "facts" + " note",
                 "I stopped both runs"):
        assert rx.search(line), line
    for line in ("an onnxruntime session", "the issue of forgetting", "we compute the interval"):
        assert not rx.search(line), line
