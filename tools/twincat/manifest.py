"""The manifest of an export: `<Project>/.ttb-export.json`.

It lists what the last export wrote and owns, so that the next one touches
nothing else:

    {
      "format": 1,
      "project": "TtbBeltControl",
      "files": {"POUs/Programs/PRG_Main.TcPOU": "sha256:...", ...},
      "plcproj": {"properties": [...], "Compile": [...], "Folder": [...], "PlaceholderReference": [...]}
    }

`files` are the project's files the export wrote (paths relative to the
project folder, with `/`; the .plcproj, which XAE edits, is merged and not
listed), each with the SHA-256 of its bytes as written; `plcproj` the
properties and the items (by Include) it owns in the .plcproj. The JSON is
written sorted, with `\\n` line ends, so that an export of unchanged sources
leaves it byte for byte as it was.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

from tools.twincat.errors import ExportError

MANIFEST_NAME = ".ttb-export.json"
MANIFEST_FORMAT = 1


@dataclass
class Manifest:
    project: str
    files: dict[str, str] = field(default_factory=dict)  # relative path -> "sha256:<hex>"
    plcproj: dict[str, list[str]] = field(default_factory=dict)  # "properties" or item kind -> names

    def text(self) -> str:
        data = {"format": MANIFEST_FORMAT, "project": self.project, "files": dict(sorted(self.files.items())),
                "plcproj": {kind: list(names) for kind, names in sorted(self.plcproj.items())}}
        return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


def digest(data: bytes) -> str:
    return "sha256:" + hashlib.sha256(data).hexdigest()


def load_manifest(project_dir: Path) -> Manifest | None:
    """The manifest of the last export into project_dir (None: there was none)."""
    path = project_dir / MANIFEST_NAME
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        if data.get("format") != MANIFEST_FORMAT:
            raise ValueError(f"format {data.get('format')!r}, expected {MANIFEST_FORMAT}")
        files = {str(k): str(v) for k, v in data["files"].items()}
        plcproj = {str(k): [str(n) for n in v] for k, v in data["plcproj"].items()}
        return Manifest(str(data["project"]), files, plcproj)
    except (ValueError, KeyError, TypeError, AttributeError) as exc:
        raise ExportError(f"{path}: not a manifest of `ttb export twincat` ({exc}); without it the export cannot "
                          "tell its own files from others: restore it, or delete it to adopt nothing") from exc


def write_manifest(project_dir: Path, manifest: Manifest) -> bool:
    """Write the manifest (LF, UTF-8, no BOM); True when it changed."""
    path = project_dir / MANIFEST_NAME
    data = manifest.text().encode("utf-8")
    if path.is_file() and path.read_bytes() == data:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)
    return True
