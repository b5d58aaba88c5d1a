"""All that the command line prints: standard output and standard error, with the control
characters of user data escaped.

A results file, a preset's title, a file's name or a stimulus's name may hold ESC,
BEL or a bidirectional override; printed raw they would set the window title,
clear the screen or reverse the line (see printable). So every command hands
what it prints to `say` (stdout) or `tell` (stderr), never to print itself.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterable

from afterimage_video.errors import OutputError
from afterimage_video.printable import printable, shortened_quotes
from afterimage_video.program import PROG


class StdoutError(OutputError):
    """Standard output cannot be written (a full disk, /dev/full, a device error)."""


def stdout_problem(error: OSError) -> str:
    return f"standard output: cannot write: {error.strerror or error}"


def say(text: str) -> None:
    """Print to standard output, control characters from files escaped (see printable);
    a failed write is an error of its own, not a traceback."""
    try:
        print(printable(text, keep_newlines=True))
    except BrokenPipeError:
        raise
    except OSError as error:
        raise StdoutError(stdout_problem(error)) from None


def tell(line: str, keep_newlines: bool = False) -> None:
    """Print a line to standard error, escaped as `say` does; a terminal that is gone (a
    closed window gives EIO) is no reason for a traceback."""
    shown = printable(line, keep_newlines)
    with contextlib.suppress(OSError):
        print(shown if keep_newlines else shortened_quotes(shown), file=sys.stderr, flush=True)


def tell_notes(notes: Iterable[str]) -> None:
    """A command's notes (what it did, what a user may want to know), a line each."""
    for note in notes:
        tell(f"{PROG}: note: {note}")
