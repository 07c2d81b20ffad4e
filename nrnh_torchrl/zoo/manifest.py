"""The shipped agents' manifest (``zoo/manifest.json``) and ``checkpoint=zoo:<name>`` resolution.

Each entry names its files with their SHA-256 and size; every resolution checks them, so a damaged or
replaced weight file is an error naming the entry and the file, never a wrong result. Zoo files hold plain
tensors and containers only (no pickled classes), so they load with ``torch.load(weights_only=True)`` and stay
loadable whatever the code's module layout.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from nrnh_torchrl.core.checkpoint import file_sha256 as sha256_of
from nrnh_torchrl.core.errors import CheckpointError, ConfigError

PREFIX = "zoo:"
ZOO_DIR = Path(__file__).resolve().parents[2] / "zoo"
MANIFEST = "manifest.json"
FORMAT = 1
KINDS = ("offpolicy", "trifold", "tabular")


@dataclass(frozen=True)
class ZooEntry:
    """One shipped agent: its manifest record and the folder its files are relative to."""

    name: str
    record: Mapping
    root: Path

    @property
    def kind(self) -> str:
        return str(self.record["kind"])

    @property
    def files(self) -> Mapping[str, Mapping]:
        return self.record["files"]

    def path(self, role: str = "agent") -> Path:
        """The verified file of ``role`` (``agent``, ``cnn1``, ``cnn2``): CheckpointError when it is missing or its
        bytes are not the manifest's."""
        if role not in self.files:
            raise CheckpointError(f"zoo entry {self.name!r} has no {role!r} file; it has: {', '.join(self.files)}")
        spec = self.files[role]
        path = self.root / spec["path"]
        if not path.is_file():
            raise CheckpointError(f"zoo entry {self.name!r}: its {role} file {spec['path']} is missing "
                                  f"from {self.root}")
        digest = sha256_of(path)
        if digest != spec["sha256"]:
            raise CheckpointError(f"zoo entry {self.name!r}: {spec['path']} has SHA-256 {digest[:16]}..., the manifest "
                                  f"records {spec['sha256'][:16]}... (the file is damaged or the manifest is stale)")
        return path


def is_zoo(target: object) -> bool:
    return isinstance(target, str) and target.startswith(PREFIX)


def load_manifest(root: Path = ZOO_DIR) -> dict:
    path = Path(root) / MANIFEST
    if not path.is_file():
        return {"format": FORMAT, "agents": {}}
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise CheckpointError(f"{path} is not valid JSON ({exc})") from exc
    if data.get("format") != FORMAT or not isinstance(data.get("agents"), dict):
        raise CheckpointError(f"{path} is not a zoo manifest (format {FORMAT} with an 'agents' table)")
    return data


def entries(root: Path = ZOO_DIR) -> dict[str, ZooEntry]:
    return {name: ZooEntry(name, rec, Path(root)) for name, rec in load_manifest(root)["agents"].items()}


def entry(name: str, root: Path = ZOO_DIR) -> ZooEntry:
    """The entry called ``name`` (``zoo:`` prefix optional); an unknown name lists the known ones."""
    name = name[len(PREFIX):] if name.startswith(PREFIX) else name
    known = entries(root)
    if name not in known:
        raise ConfigError(f"checkpoint=zoo:{name}: no such zoo agent; known: {', '.join(sorted(known)) or '(none)'}")
    return known[name]


def resolve(target: str, kinds: tuple[str, ...] = KINDS, root: Path = ZOO_DIR) -> tuple[ZooEntry, Path]:
    """``zoo:<name>`` -> (entry, its verified agent file); ``kinds`` are the kinds the caller can use."""
    found = entry(target, root)
    if found.kind not in kinds:
        raise ConfigError(f"checkpoint=zoo:{found.name} is a {found.record.get('work', '?')} {found.kind} agent "
                          f"(observation {found.record.get('observation', '?')}); this command takes "
                          f"{' or '.join(kinds)} agents")
    return found, found.path("agent")
