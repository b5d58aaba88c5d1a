"""Writes that are all or nothing.

Every output is written to a temporary file beside its target and renamed over
it only when all outputs of the run are complete, so a failed or interrupted
run leaves no partial file and never clobbers an earlier good output. Folders
made for the outputs are removed again if the run fails (those it made, and
only while empty), and every error names the output the user asked for, never
the temporary file. A run killed outright (SIGKILL) cannot clean up: its
temporary file stays, hidden and named with its process id, and the next write
of the same target removes it.
"""

from __future__ import annotations

import contextlib
import glob
import os
import stat
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

from afterimage_video.errors import InputError, InternalError, OutputError, reworded

Writer = Callable[[Path], None]


def temporary_path(target: Path) -> Path:
    """A hidden name beside the target that keeps its suffix (writers pick formats by it)."""
    return target.with_name(f".{target.stem}.partial-{os.getpid()}{target.suffix}")


def _is_running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, but another user's
        return True
    return True


def remove_stale_temporaries(target: Path) -> None:
    """Remove the temporary files of runs that were killed outright (SIGKILL, power loss).

    Such a run had no chance to clean up; its temporary file carries its
    process id, so one whose process is gone is known to be abandoned.
    """
    prefix, suffix = f".{target.stem}.partial-", target.suffix
    try:
        found = list(target.parent.glob(f"{glob.escape(prefix)}*{glob.escape(suffix)}"))
    except OSError:
        return
    for path in found:
        pid = path.name[len(prefix) : len(path.name) - len(suffix)]
        if pid.isdigit() and int(pid) != os.getpid() and not _is_running(int(pid)):
            with contextlib.suppress(OSError):
                path.unlink()


def check_distinct(named: Iterable[tuple[str, Path]]) -> None:
    """Refuse two outputs, each given as (role, path), that would be one and the same file."""
    seen: dict[Path, tuple[str, Path]] = {}
    for role, path in named:
        key = Path(os.path.realpath(path))
        if key in seen:
            first_role, first = seen[key]
            message = (
                f"{first} ({first_role}) and {path} ({role}) are the same file;"
                " give them different names"
            )
            raise InputError(message)
        seen[key] = (role, path)


def _missing_folders(directory: Path) -> tuple[Path, list[Path]]:
    """The nearest existing folder (or file) of `directory` and its parents, and the
    missing ones below it, innermost first."""
    missing: list[Path] = []
    folder = directory
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    return folder, missing


def _folders_to_make(directory: Path) -> list[Path]:
    """The missing folders of `directory` and its parents, innermost first; refused if a
    file stands at it or above it, where no folder can be made."""
    existing, missing = _missing_folders(directory)
    if not existing.is_dir():
        message = f"{existing}: is a file, not a folder; it cannot hold an output"
        raise OutputError(message)
    return missing


def check_output_folder(directory: Path) -> None:
    """Refuse an output folder that cannot be made before any work is done (a batch would
    otherwise fail the same way once per output)."""
    _folders_to_make(directory)


def _make_folders(directory: Path) -> list[Path]:
    """Make the folder and any missing parents; returns those made here, outermost first."""
    missing = _folders_to_make(directory)
    made: list[Path] = []
    try:
        for folder in reversed(missing):
            try:
                folder.mkdir()
            except FileExistsError:  # made meanwhile by someone else: not ours to remove
                continue
            made.append(folder)
    except OSError as error:
        _remove_empty(made)
        message = f"{directory}: cannot create output folder: {error.strerror}"
        raise OutputError(message) from None
    if not os.access(directory, os.W_OK):
        _remove_empty(made)
        message = f"{directory}: output folder is not writable"
        raise OutputError(message)
    return made


def _remove_empty(folders: list[Path]) -> None:
    """Remove folders, innermost first, where they are still empty."""
    for folder in reversed(folders):
        with contextlib.suppress(OSError):
            folder.rmdir()


def _naming_target(message: str, temporary: Path, target: Path) -> str:
    """A writer's message about its temporary file, told of the target instead."""
    message = message.replace(str(temporary), str(target)).replace(temporary.name, target.name)
    return message if str(target) in message else f"{target}: {message}"


def _cannot_write(error: OSError, target: Path) -> str:
    # Whatever file the error names (the temporary one, or none, as for a full disk),
    # the user knows only the target.
    reason = error.strerror or str(error) or type(error).__name__
    return f"{target}: cannot write: {reason}"


def _write_one(write: Writer, temporary: Path, target: Path) -> None:
    try:
        write(temporary)
    except OSError as error:
        raise OutputError(_cannot_write(error, target)) from None
    except (OutputError, InternalError) as error:
        raise reworded(error, _naming_target(str(error), temporary, target)) from None


def _refuse_special(target: Path) -> None:
    """Refuse an output where a FIFO, a device or a socket stands: renaming over it would
    replace it (/dev/null, run as root) with a regular file."""
    try:
        mode = target.lstat().st_mode
    except OSError:  # nothing there yet (or not to be seen): an ordinary new file
        return
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode) or stat.S_ISDIR(mode)):
        message = f"{target}: is a FIFO, a device or a socket, not a file; give a file name"
        raise OutputError(message)


def write_all(outputs: Mapping[Path, Writer]) -> None:
    """Run each writer on a temporary path, then move all results into place."""
    check_distinct(("output", target) for target in outputs)
    made: list[Path] = []
    written: list[tuple[Path, Path]] = []
    complete = False
    try:
        for target in outputs:
            if target.is_dir():
                message = f"{target}: is a folder; give a file name"
                raise OutputError(message)
            _refuse_special(target)
            made += _make_folders(target.parent)
        for target, write in outputs.items():
            remove_stale_temporaries(target)
            temporary = temporary_path(target)
            written.append((temporary, target))
            _write_one(write, temporary, target)
        for temporary, target in written:
            try:
                os.replace(temporary, target)
            except OSError as error:
                raise OutputError(_cannot_write(error, target)) from None
        complete = True
    finally:
        for temporary, _ in written:
            # Any failure to remove a temporary file (never made, or its folder gone or
            # not a folder) must not hide the error that ended the run.
            with contextlib.suppress(OSError):
                temporary.unlink()
        if not complete:
            _remove_empty(made)
