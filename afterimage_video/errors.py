"""One error hierarchy for everything a user can fix by changing the input.

The CLI turns any :class:`AfterimageError` into exit status 2 and a single
``afterimage-video: error: ...`` line; anything else is a bug and keeps its
traceback.
"""

from __future__ import annotations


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


class FontError(ShapeError):
    """A font file cannot be read, or lacks a glyph that the text needs."""


class OutputError(AfterimageError):
    """An output cannot be written where it was asked for."""
