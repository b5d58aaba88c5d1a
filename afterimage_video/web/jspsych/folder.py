"""A study folder written whole or not at all, and never over anyone's work.

The files are written into a hidden folder beside the study's and moved into place when all
are complete, so that a failed or interrupted run leaves the folder as it was. A folder that
is already there is replaced only if it is empty, or a study folder this tool wrote whose
files are all as written: its ``afterimage-study.json`` lists every file with its SHA-256.
A ``timeline.js`` edited since, a data file saved into the folder or any file of another's
is named and the run refused (move it out, or give another folder), so that a researcher's
edits are never lost to a second run.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError, OutputError
from afterimage_video.output.export.clash import Input
from afterimage_video.program import PROG, package_version

MARKER = "afterimage-study.json"


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def marker_document(files: Mapping[str, bytes], command: str) -> dict[str, Any]:
    """What the marker records: who wrote the folder, and every file's SHA-256."""
    return {
        "written_by": f"{PROG} {package_version()}",
        "command": command,
        "files": {name: digest(data) for name, data in sorted(files.items())},
    }


def _present(folder: Path) -> list[str]:
    """Every file under `folder`, as a relative path with forward slashes."""
    found = []
    for path in sorted(folder.rglob("*")):
        if path.is_file() or path.is_symlink() or not path.is_dir():
            found.append(path.relative_to(folder).as_posix())
    return found


def _recorded(folder: Path) -> dict[str, str] | None:
    """The files the marker lists, or None if there is no readable marker of ours."""
    try:
        document = json.loads((folder / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = document.get("files") if isinstance(document, dict) else None
    if not isinstance(files, dict) or not str(document.get("written_by", "")).startswith(PROG):
        return None
    return {str(name): str(value) for name, value in files.items()}


def check_study_folder(folder: Path) -> None:
    """Refuse, before any work, a folder that this run may not replace."""
    if not folder.exists() and not folder.is_symlink():
        return
    if not folder.is_dir():
        message = f"{folder}: is a file; a study is a folder: give a new or empty folder"
        raise InputError(message)
    present = _present(folder)
    if not present:
        return
    recorded = _recorded(folder)
    if recorded is None:
        message = (
            f"{folder}: is not empty and holds no study written by {PROG} ({MARKER});"
            " give a new or empty folder"
        )
        raise InputError(message)
    for name in present:
        if name == MARKER:
            continue
        path = folder / name
        if name not in recorded or path.is_symlink():
            message = (
                f"{folder}: holds {name}, which {PROG} did not write; the study folder is"
                " replaced whole: move the file out, or give another folder"
            )
            raise InputError(message)
        if digest(path.read_bytes()) != recorded[name]:
            message = (
                f"{folder}: {name} was changed since {PROG} wrote it; the study folder is"
                " replaced whole: keep your version elsewhere, or give another folder"
            )
            raise InputError(message)


def refuse_inputs_inside(folder: Path, inputs: Iterable[Input]) -> None:
    """Refuse an input that lies in the folder the run replaces."""
    where = Path(os.path.realpath(folder))
    for role, path in inputs:
        if Path(os.path.realpath(path)).is_relative_to(where):
            message = (
                f"-o {folder}: holds {role} {path}, which this run reads; the study folder is"
                " replaced whole: give another folder, or move the input out of it"
            )
            raise InputError(message)


def _missing_parents(folder: Path) -> list[Path]:
    missing = []
    parent = folder.parent
    while not parent.exists() and parent != parent.parent:
        missing.append(parent)
        parent = parent.parent
    if not parent.is_dir():
        message = f"{parent}: is a file, not a folder; it cannot hold the study"
        raise OutputError(message)
    return missing


def _write_files(staging: Path, files: Mapping[str, bytes]) -> None:
    for name, data in files.items():
        target = staging / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)


def write_study_folder(folder: Path, files: Mapping[str, bytes], command: str) -> None:
    """Write `files` (relative path -> bytes) and the marker as the folder, all or nothing."""
    check_study_folder(folder)
    missing = _missing_parents(folder)
    staging = folder.with_name(f".{folder.name}.partial-{os.getpid()}")
    old = folder.with_name(f".{folder.name}.old-{os.getpid()}")
    marker = json.dumps(marker_document(files, command), indent=1) + "\n"
    moved_away = False
    done = False
    try:
        for parent in reversed(missing):
            parent.mkdir()
        shutil.rmtree(staging, ignore_errors=True)
        staging.mkdir()
        _write_files(staging, {**files, MARKER: marker.encode("utf-8")})
        if folder.exists():
            os.replace(folder, old)
            moved_away = True
        os.replace(staging, folder)
        done = True
    except OSError as error:
        message = f"{folder}: cannot write the study: {error.strerror or error}"
        raise OutputError(message) from None
    finally:
        if not done:
            shutil.rmtree(staging, ignore_errors=True)
            if moved_away:
                with contextlib.suppress(OSError):
                    os.replace(old, folder)
            for parent in missing:
                with contextlib.suppress(OSError):
                    parent.rmdir()
        else:  # the earlier study, moved aside, goes only once the new one is in place
            shutil.rmtree(old, ignore_errors=True)
