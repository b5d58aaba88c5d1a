"""One error hierarchy for everything a user can fix by changing the input, and one class for
everything they cannot.

The CLI turns any :class:`AfterimageError` into exit status 2 and a single
``afterimage-video: error: ...`` line. An :class:`InternalError` is a fault of
this program or of a program it runs (ffmpeg crashed, an encoder's output broke
a rule the writers check): exit status 1, its traceback, the line
``afterimage-video: internal error: ...``, the command that failed, and a
request to report it (:meth:`InternalError.report`). Any other exception is a
bug too, and keeps its traceback.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, TypeVar

from afterimage_video.program import PROG


class AfterimageError(Exception):
    """Base class: the message names the file, key or value and what would be right."""


class InputError(AfterimageError):
    """A value given on the command line or in a file is out of range or malformed."""


class RuleSetError(InputError):
    """A rule set is malformed, or cannot do what is asked of it."""


class ShapeError(InputError):
    """A shape (text, SVG, bitmap, grid, pattern) cannot be turned into a target grid."""


class FitError(ShapeError):
    """A shape does not fit the grid of cells, or covers none of it."""


class Misfit(Protocol):
    """What a word too large for the grid knows of itself: its error, given the blur."""

    def message(self, blur: int = 1) -> str: ...


class WordMisfitError(FitError):
    """A word larger than the grid; the message suggests a square, at least `blur` if it can."""

    def __init__(self, misfit: Misfit, blur: int = 1) -> None:
        super().__init__(misfit.message(blur))
        self.misfit = misfit


class FontError(ShapeError):
    """A font file cannot be read, or lacks a glyph that the text needs."""


class GlyphSourceError(FontError):
    """The grid font's glyph source is malformed; the message names the line."""


class OutputError(AfterimageError):
    """An output cannot be written where it was asked for."""


class InternalError(Exception):
    """Not the input's doing, so no AfterimageError: ffmpeg crashed or was killed, or what an
    encoder gave broke a rule that the writers check (a repeat frame that is no exact copy, a
    decoded picture of the wrong size, a stream that does not parse). `command` is the
    command whose run or output failed, where there was one."""

    def __init__(self, message: str, command: Sequence[str] | None = None) -> None:
        super().__init__(message)
        self.command = tuple(command) if command else None

    def __reduce__(self) -> tuple[type[InternalError], tuple[str, tuple[str, ...] | None]]:
        return type(self), (str(self), self.command)  # across processes, command included

    def report(self, program: str = PROG) -> str:
        """What the user is shown: the traceback, the error, the command, and a request for
        a report, since nothing in the input would change it."""
        import traceback

        where = "".join(traceback.format_exception(self)).rstrip("\n")
        return f"{where}\n{self.told(program)}"

    def told(self, program: str = PROG) -> str:
        """The report without its traceback: the lines a page shows (the studio's)."""
        import shlex

        lines = [f"{program}: internal error: {self}"]
        if self.command is not None:
            lines.append(f"{program}: the command was: {shlex.join(self.command)}")
        lines.append(
            f"{program}: this is a fault of {program} or of the ffmpeg it runs, not of the"
            " input; please report it with the lines above"
        )
        return "\n".join(lines)


Told = TypeVar("Told", bound=Exception)


def reworded(error: Told, message: str) -> Told:
    """The same error in other words (the output it was for named, a temporary file's name
    replaced by the target's): an InternalError keeps its command and the traceback of where
    it was raised, which is what a report needs."""
    if isinstance(error, InternalError):
        again = InternalError(message, error.command).with_traceback(error.__traceback__)
        return again  # type: ignore[return-value]  # Told is InternalError here
    return type(error)(message)
