"""Finding presets and reading their titles, without building them: what `presets list` and
a preset named on the command line need, kept apart from :mod:`presets` so that listing
them loads no renderer."""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.sourcefile import read_toml, stands_at


def preset_error(path: Path, key: str, what: str) -> InputError:
    return InputError(f"{path}: key {key!r}: {what}")


def read_document(path: Path) -> dict[str, Any]:
    return read_toml(path, "preset", InputError)


def preset_title(path: Path) -> str:
    """The preset's one-line title, read without building its targets."""
    return document_title(read_document(path), path)


def document_title(document: dict[str, Any], path: Path) -> str:
    title = document.get("title")
    if not isinstance(title, str) or not title.strip():
        raise preset_error(path, "title", "give a one-line title (a string)")
    return " ".join(title.split())


def packaged_presets_dir() -> Path:
    """The presets shipped with the package (the repository's presets/ folder)."""
    return Path(str(resources.files("afterimage_video.shipped_presets")))


def preset_files(directory: Path) -> list[Path]:
    """The presets in a folder; the files they use (rule sets, drawings) live in subfolders."""
    if not directory.is_dir():
        message = f"{directory}: not a folder of presets"
        raise InputError(message)
    return sorted(directory.glob("*.toml"), key=lambda p: p.name)


def find_preset(name_or_path: str) -> Path:
    """A preset file by path, or a packaged preset by name (with or without .toml). Whatever
    stands at the path (a FIFO, a device, a folder) is handed to the reader, which says what
    it is; only where nothing does is the path called missing."""
    path = Path(name_or_path)
    if stands_at(path):
        return path
    packaged = packaged_presets_dir() / (path.stem + ".toml")
    if path.parent == Path() and packaged.is_file():
        return packaged
    if path.is_dir():
        return path
    message = (
        f"{name_or_path}: no such preset file or packaged preset"
        " (afterimage-video presets list shows them)"
    )
    raise InputError(message)
