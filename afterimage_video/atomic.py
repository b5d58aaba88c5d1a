"""Writes that are all or nothing.

Every output is written to a temporary file beside its target and renamed over
it only when all outputs of the run are complete, so a failed or interrupted
run leaves no partial file and never clobbers an earlier good output.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Mapping
from pathlib import Path

from .errors import OutputError

Writer = Callable[[Path], None]


def temporary_path(target: Path) -> Path:
    """A hidden name beside the target that keeps its suffix (writers pick formats by it)."""
    return target.with_name(f".{target.stem}.partial-{os.getpid()}{target.suffix}")


def _prepare_directory(directory: Path) -> None:
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        message = f"{directory}: cannot create output folder: {error.strerror}"
        raise OutputError(message) from None
    if not os.access(directory, os.W_OK):
        message = f"{directory}: output folder is not writable"
        raise OutputError(message)


def write_all(outputs: Mapping[Path, Writer]) -> None:
    """Run each writer on a temporary path, then move all results into place."""
    for target in outputs:
        if target.is_dir():
            message = f"{target}: is a folder; give a file name"
            raise OutputError(message)
        _prepare_directory(target.parent)
    written: list[tuple[Path, Path]] = []
    try:
        for target, write in outputs.items():
            temporary = temporary_path(target)
            written.append((temporary, target))
            write(temporary)
        for temporary, target in written:
            os.replace(temporary, target)
    except OSError as error:
        message = f"{error.filename or 'output'}: cannot write: {error.strerror}"
        raise OutputError(message) from None
    finally:
        for temporary, _ in written:
            with contextlib.suppress(FileNotFoundError):
                temporary.unlink()
