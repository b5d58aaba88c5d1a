"""Shapes to target grids: one afterimage rank (1..|A|) per cell.

A target spec says what to show; :func:`target_grid` turns it into the int
array the rule set encodes. Coverage at or above one half puts a cell in the
shape, so a cell is drawn when most of it is ink.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ShapeError
from .grid import Geometry
from .text import DEFAULT_LETTER_HEIGHT, word_coverage

Grid = np.ndarray[Any, np.dtype[np.int64]]
Coverage = np.ndarray[Any, np.dtype[np.float64]]

COVERAGE_THRESHOLD = 0.5


@dataclass(frozen=True)
class TextTarget:
    """A word at one level on a background at another; None means the default level."""

    word: str
    font: Path | None = None
    letter_height: float = DEFAULT_LETTER_HEIGHT
    level: int | None = None  # default: the lightest level, a_|A|
    background: int | None = None  # default: the darkest level, a_1

    @property
    def label(self) -> str:
        return f"text {self.word!r}"


TargetSpec = TextTarget


def _checked_level(value: int | None, default: int, levels: int, what: str) -> int:
    level = default if value is None else value
    if not 1 <= level <= levels:
        message = f"{what} level {level} is outside 1..{levels}, the rule set's levels"
        raise ShapeError(message)
    return level


def coverage_to_ranks(coverage: Coverage, level: int, background: int) -> Grid:
    """Cells mostly covered get `level`, the others `background`."""
    inside = coverage >= COVERAGE_THRESHOLD
    return np.where(inside, level, background).astype(np.int64)


def target_grid(spec: TargetSpec, geometry: Geometry, levels: int) -> Grid:
    """The rank of every cell for one target, shape (rows, columns)."""
    level = _checked_level(spec.level, levels, levels, f"{spec.label}:")
    background = _checked_level(spec.background, 1, levels, f"{spec.label}: background")
    if level == background:
        message = f"{spec.label}: the word and its background are both at level {level}"
        raise ShapeError(message)
    coverage = word_coverage(spec.word, geometry, spec.font, spec.letter_height)
    grid = coverage_to_ranks(coverage, level, background)
    if not np.any(grid == level):
        message = f"{spec.label} covers no cell at this square size; use a larger letter height"
        raise ShapeError(message)
    return grid


_TEXT_KEYS = {"text", "font", "letter_height", "level", "background"}


def target_from_entry(entry: dict[str, Any], where: str, base: Path) -> TargetSpec:
    """One target from a preset table such as ``{text = "hello", level = 2}``.

    `where` names the file and entry in error messages; relative file names
    (fonts, drawings) are taken relative to `base`, the preset's folder.
    """
    if "text" not in entry:
        message = f"{where}: a target needs a shape key: 'text'"
        raise ShapeError(message)
    unknown = sorted(set(entry) - _TEXT_KEYS)
    if unknown:
        known = ", ".join(sorted(_TEXT_KEYS))
        message = f"{where}: unknown key {unknown[0]!r} for a text target; known: {known}"
        raise ShapeError(message)
    word = entry["text"]
    if not isinstance(word, str):
        message = f"{where}: 'text' must be a string, not {word!r}"
        raise ShapeError(message)
    font = entry.get("font")
    return TextTarget(
        word=word,
        font=None if font is None else base / str(font),
        letter_height=float(entry.get("letter_height", DEFAULT_LETTER_HEIGHT)),
        level=_optional_int(entry, "level", where),
        background=_optional_int(entry, "background", where),
    )


def _optional_int(entry: dict[str, Any], key: str, where: str) -> int | None:
    value = entry.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        message = f"{where}: {key!r} must be a whole number (a level rank), not {value!r}"
        raise ShapeError(message)
    return value
