"""No output replaces a file its own run reads.

`render --image in.png --sheet in.png` would draw the sheet over the drawing
it was made from, and `--stills DIR` or `--preview DIR` could do the same to an
input kept in that folder. Every command that writes compares each of its
outputs with each of its inputs before any work, and refuses a clash in one
line, so that every file stays as it was. Paths are compared resolved (``..``
and symbolic links followed, so a link to the input is the input), and files
that exist by device and inode too (a hard link is the same file under another
name; so is a name differing in case on a file system that ignores case).

An output folder is compared by the names the run writes or removes in it: the
stills' ``bias.png`` and numbered stills (an earlier render's are removed), the
previews, a PNG sequence's frames.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from afterimage_video.errors import InputError

# An input: what it is ("--image", "the preset", ...) and its path.
Input = tuple[str, Path]


@dataclass(frozen=True)
class Written:
    """An output of a run: one file, or (with `names`) the files of a folder whose names
    `names` accepts, those the run writes or removes there."""

    flag: str  # the option that names it: "-o", "--sheet"
    path: Path
    names: Callable[[str], bool] | None = None
    called: str | None = None  # how messages name it, if not by its flag and path

    @property
    def shown(self) -> str:
        return self.called or f"{self.flag} {self.path}"


@dataclass(frozen=True)
class _Identity:
    """A path as the file system sees it: as given (made absolute), resolved, and, if it
    exists, its file."""

    given: str
    resolved: str
    file: tuple[int, int] | None  # (st_dev, st_ino)


def _identity(path: Path) -> _Identity:
    given, resolved = os.path.abspath(path), os.path.realpath(path)
    try:
        status = os.stat(path)
    except (OSError, ValueError):  # missing, unreadable, or a name no system takes
        return _Identity(given, resolved, None)
    return _Identity(given, resolved, (status.st_dev, status.st_ino))


def _same(output: _Identity, source: _Identity) -> str | None:
    """How the output is the input: '' by name, a phrase for the other ways; None if not."""
    if output.given == source.given:
        return ""
    if output.resolved == source.resolved:
        return " (the same file, through a symbolic link)"
    if output.file is not None and output.file == source.file:
        return " (the same file under another name: a hard link)"
    return None


def _replaced_in(folder: Path, names: Callable[[str], bool], source: _Identity) -> str | None:
    """The name under which the outputs of `folder` (those `names` accepts) would replace the
    input, or None."""
    where = _identity(folder)
    for candidate in (source.given, source.resolved):
        name = os.path.basename(candidate)
        if names(name) and os.path.dirname(candidate) in (where.given, where.resolved):
            return name
    if source.file is None:
        return None
    with contextlib.suppress(OSError):  # a folder not there yet holds nothing
        for name in sorted(os.listdir(folder)):
            if names(name) and _identity(folder / name).file == source.file:
                return name
    return None


def _clash(written: Written, role: str, path: Path, source: _Identity) -> str | None:
    """The message if `written` would replace the input; None if it would not."""
    where = written.shown
    if written.names is None:
        how = _same(_identity(written.path), source)
        if how is None:
            return None
        return (
            f"{where}: is {role} {path}, which this run reads{how}; writing it would replace"
            " it: give the output another name"
        )
    name = _replaced_in(written.path, written.names, source)
    if name is None:
        return None
    linked = "" if name == path.name else " (the same file)"
    return (
        f"{where}: its {name} would replace {role} {path}{linked}, which this run reads;"
        " give another folder, or move the input out of it"
    )


def refuse_clashes(outputs: Iterable[Written], inputs: Iterable[Input]) -> None:
    """Refuse, before any work, an output that would replace an input of the same run."""
    sources = [(role, path, _identity(path)) for role, path in inputs]
    for written in outputs:
        for role, path, source in sources:
            message = _clash(written, role, path, source)
            if message is not None:
                raise InputError(message)
