"""The studio's folder (--out): the uploads it renders from, the presets and videos it exports.

The browser never names a path that the server reads or writes. An upload is stored as
``files/STEM-HASH.SUFFIX``: a stem of the sent name cut to letters, digits, '-' and '_',
the first 12 hex digits of the content's SHA-256 (so a name always stands for the same
bytes, and a font loaded once stays loaded), and a suffix from the kind's own list.
Uploads obey the bounds of the files the command line reads; exports are named after the
sequence by the server. A preset exported into the folder names its files as
``files/...``, beside it, so that ``render OUT/NAME.toml`` reads them as the studio did.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.shapes.bitmap.bitmap import MAX_IMAGE_BYTES
from afterimage_video.shapes.grids.asciigrid import MAX_BYTES as MAX_GRID_BYTES
from afterimage_video.shapes.svg.drawing import MAX_BYTES as MAX_SVG_BYTES
from afterimage_video.shapes.text.text import MAX_FONT_BYTES
from afterimage_video.sourcefile import MAX_TOML_BYTES, read_limited

FILES = "files"


@dataclass(frozen=True)
class UploadKind:
    """What a kind of upload may be: its largest size (the command line's bound) and suffixes."""

    noun: str
    limit: int
    suffixes: tuple[str, ...]


UPLOADS = {
    "font": UploadKind("font", MAX_FONT_BYTES, (".ttf", ".otf", ".woff", ".woff2", ".ttc", ".otc")),
    "svg": UploadKind("SVG", MAX_SVG_BYTES, (".svg",)),
    "image": UploadKind(
        "image",
        MAX_IMAGE_BYTES,
        (".png", ".jpg", ".jpeg", ".gif", ".bmp", ".tif", ".tiff", ".webp"),
    ),
    "grid": UploadKind("ASCII grid", MAX_GRID_BYTES, (".txt",)),
    "rules": UploadKind("rule set", MAX_TOML_BYTES, (".toml",)),
    "display": UploadKind("display profile", MAX_TOML_BYTES, (".toml",)),
    "preset": UploadKind("preset", MAX_TOML_BYTES, (".toml",)),
}
_UNSAFE = re.compile(r"[^A-Za-z0-9_-]+")


def safe_stem(name: str, fallback: str) -> str:
    """A file name's stem as letters, digits, '-' and '_' (at most 40), or `fallback`."""
    stem = _UNSAFE.sub("-", Path(name).stem).strip("-_")[:40]
    return stem or fallback


def upload_kind(kind: str) -> UploadKind:
    found = UPLOADS.get(kind)
    if found is None:
        message = f"upload kind {kind!r}: give one of {', '.join(UPLOADS)}"
        raise InputError(message)
    return found


def upload_suffix(kind: UploadKind, name: str) -> str:
    suffix = Path(name).suffix.lower()
    if suffix not in kind.suffixes:
        message = f"{name!r}: a {kind.noun} file ends in {', '.join(kind.suffixes)}"
        raise InputError(message)
    return suffix


def check_upload_size(kind: UploadKind, name: str, size: int) -> None:
    """An upload larger than the command line reads for its kind is refused before storing."""
    if size > kind.limit:
        message = f"{name!r}: larger than {kind.limit:,} bytes, the limit for {kind.noun} files"
        raise InputError(message)


class Workspace:
    """The folder the studio writes into; every name in it is made here."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.exported: dict[str, Path] = {}  # download name -> file, only what was made here

    @property
    def files(self) -> Path:
        return self.out / FILES

    def store(self, kind_name: str, name: str, data: bytes) -> str:
        """An upload stored under a name made safe; its name relative to the folder."""
        from afterimage_video.api.outputs import write_bytes

        kind = upload_kind(kind_name)
        check_upload_size(kind, name, len(data))
        suffix = upload_suffix(kind, name)
        digest = hashlib.sha256(data).hexdigest()[:12]
        stored = f"{safe_stem(name, kind_name)}-{digest}{suffix}"
        target = self.files / stored
        if not (target.is_file() and target.read_bytes() == data):
            write_bytes(target, data)
        return f"{FILES}/{stored}"

    def adopt_file(self, path: Path, kind_name: str) -> str:
        """A file a preset names, copied in as an upload (read within the same bound)."""
        kind = upload_kind(kind_name)
        data = read_limited(path, kind.limit, kind.noun, InputError)
        suffix = path.suffix.lower() if path.suffix.lower() in kind.suffixes else kind.suffixes[0]
        return self.store(kind_name, path.stem + suffix, data)

    def export_path(self, name: str) -> Path:
        """Where an export of this (server-made) name goes; remembered for its download."""
        path = self.out / name
        self.exported[name] = path
        return path

    def download(self, name: str) -> Path | None:
        """An exported file by its name, None for a name the studio did not make."""
        path = self.exported.get(name)
        return path if path is not None and path.is_file() else None

    def store_rule_set(self, name: Any, pairs: Any) -> tuple[str, dict[str, Any]]:
        """A rule set edited as a table of pairs: checked as `rules show` checks a file, stored
        as a rule-set file; its name and `rules show --json`'s report (the naive model's
        check included: a contradiction is reported there, and refused by the render)."""
        from afterimage_video.rendering.display import rule_set_toml
        from afterimage_video.rules.report import report_document
        from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, rule_set_from_triples

        if not isinstance(name, str) or not name.strip() or name in BUILTIN_RULE_SETS:
            message = f"rule set name {name!r}: give a name of your own (not f1..f6)"
            raise InputError(message)
        rules = rule_set_from_triples(name.strip(), pairs, "custom rule set")
        text = rule_set_toml(rules)
        stored = self.store("rules", f"{safe_stem(name, 'rules')}.toml", text.encode("utf-8"))
        return stored, report_document(rules)


# Where each target kind keeps the file it names, and what kind of upload that file is.
_TARGET_FILES = {"text": ("font", "font"), "svg": ("svg", "svg"), "image": ("image", "image")}
_TARGET_FILES["grid"] = ("grid", "grid")


def _adopt_entry(entry: Mapping[str, Any], base: Path, space: Workspace) -> dict[str, Any]:
    out = dict(entry)
    for kind, (key, upload) in _TARGET_FILES.items():
        if kind in out and isinstance(out.get(key), str):
            file, _, number = out[key].partition("#")  # FILE.ttc#N keeps its N
            out[key] = space.adopt_file(base / file, upload) + ("#" + number if number else "")
    symbol = out.get("symbol")
    if "pattern" in out and isinstance(symbol, str):
        suffix = Path(symbol).suffix.lower()
        kind = "svg" if suffix == ".svg" else "grid" if suffix == ".txt" else "image"
        out["symbol"] = space.adopt_file(base / symbol, kind)
    elif "pattern" in out and isinstance(symbol, Mapping):
        out["symbol"] = _adopt_entry(symbol, base, space)
    return out


def adopted(document: Mapping[str, Any], base: Path, space: Workspace) -> dict[str, Any]:
    """A preset's keys with every file it names copied into the studio's folder and named
    there: the settings the studio opens it with, every one restored."""
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS

    out = dict(document)
    if isinstance(out.get("targets"), list):
        out["targets"] = [
            _adopt_entry(entry, base, space) if isinstance(entry, Mapping) else entry
            for entry in out["targets"]
        ]
    rules = out.get("rules")
    if isinstance(rules, str) and rules not in BUILTIN_RULE_SETS:
        out["rules"] = space.adopt_file(base / rules, "rules")
    display = out.get("display")
    if isinstance(display, str) and (base / display).is_file():
        out["display"] = space.adopt_file(base / display, "display")
    return out
