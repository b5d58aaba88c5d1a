"""ASCII grids: one character a cell, a legend mapping characters to ranks.

The file's lines are rows of cells, top row first. The default legend maps
the digits 1..9 to those ranks, and '.' and ' ' to the background (not part of
the shape). A file may carry its own legend in header lines before the rows,
each starting with ``legend:``::

    legend: # = 2, o = 3, . = background
    legend: ' ' = background
    ..##..
    .#oo#.

A character is written as itself, or quoted (' ', ',') where it is a space, a
comma, '=' or a quote; it stands for a level >= 1, for ``background``, or for a
CSS colour (``r = #ff0000``, ``o = orange``, ``g = rgb(0, 128, 0)``). A colour
is drawn as an SVG's fill is: in colour each channel takes its nearest level
(:mod:`afterimage_video.shapes.colour`), in grey its lightness picks the
nearest grey level (:mod:`afterimage_video.shapes.lightness`). A level is the
same level in every channel. A legend (the file's, or a preset's ``legend``
table, which overrides the file's) replaces the default one: every character
the rows use must be in it. Short lines are padded with background cells, whatever the legend, and
trailing empty lines ignored, so an editor that trims trailing spaces changes
nothing. The block is not scaled: it is centred on the crosshair (an odd extra
column or row falling right of / below it), moved by an offset, and must lie
inside the grid; cells around it are background. A file as large as the grid
therefore gives exactly its own ranks, which is what the golden test files
rely on.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afterimage_video.arrays import Grid, Mask
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import Offset, box_origin, misfit_hint
from afterimage_video.shapes.layer import Layer
from afterimage_video.sourcefile import read_limited

MAX_BYTES = 1024 * 1024
BACKGROUND = "background"


@dataclass(frozen=True)
class LegendColour:
    """A legend entry's colour: the CSS text as written, and its sRGB values (0..255)."""

    text: str
    rgb: tuple[float, float, float]


LegendValue = int | str | LegendColour  # a level, BACKGROUND or a colour
Level = int | str  # a level or BACKGROUND: a legend once its colours are levels
DEFAULT_LEGEND: dict[str, Level] = {str(rank): rank for rank in range(1, 10)} | {
    ".": BACKGROUND,
    " ": BACKGROUND,
}


@dataclass(frozen=True)
class GridFile:
    """A grid file's rows (unpadded), the file line of the first row, and its own legend."""

    lines: tuple[str, ...]
    first_line: int = 1
    legend: tuple[tuple[str, LegendValue], ...] | None = None


LEGEND_PREFIX = "legend:"
# A value is a word (2, background, #ff0000, red) or a CSS function, whose commas and
# spaces stay inside its brackets: rgb(255, 0, 0).
LEGEND_ENTRY_RE = re.compile(
    r"""\s*(?:'([^\t\r\n])'|"([^\t\r\n])"|([^\s,='"]))\s*=\s*"""
    r"""([^\s,(]*(?:\([^()]*\))?)\s*(?:,|\Z)"""
)


def legend_value(value: object, character: str, where: str) -> LegendValue:
    """A legend entry's value: a level >= 1, BACKGROUND, or a flat CSS colour (as text)."""
    if value == BACKGROUND:
        return BACKGROUND
    if isinstance(value, int) and not isinstance(value, bool) and value >= 1:
        return value
    if isinstance(value, str):
        from afterimage_video.shapes.svg.csscolour import css_colour, parse_colour

        if parse_colour(value) is not None:  # a colour, maybe refused as partly transparent
            return LegendColour(value, css_colour(value, f"{where}: legend {character!r} ="))
    message = (
        f"{where}: legend {character!r} = {value!r}: give a level >= 1, {BACKGROUND!r} or a"
        " CSS colour such as #ff0000 or red"
    )
    raise ShapeError(message)


def legend_levels(
    legend: Mapping[str, LegendValue], level_of: Callable[[LegendColour], int]
) -> dict[str, Level]:
    """The legend with every colour replaced by the level `level_of` picks for it."""
    return {
        character: level_of(value) if isinstance(value, LegendColour) else value
        for character, value in legend.items()
    }


def grey_legend(legend: Mapping[str, LegendValue], levels: int) -> dict[str, Level]:
    """In grey a colour's lightness picks the nearest level, as an SVG fill's does."""
    from afterimage_video.shapes.lightness import nearest_level, rgb_lightness

    return legend_levels(legend, lambda colour: nearest_level(rgb_lightness(*colour.rgb), levels))


def parse_legend_line(text: str, where: str) -> list[tuple[str, LegendValue]]:
    """The entries of one header line after 'legend:', e.g. "# = 2, o = 3, . = background"."""
    entries: list[tuple[str, LegendValue]] = []
    position = 0
    while position < len(text) and text[position:].strip():
        match = LEGEND_ENTRY_RE.match(text, position)
        if match is None:
            message = (
                f"{where}: cannot read the legend at {text[position:].strip()[:30]!r}; write"
                " e.g. 'legend: # = 2, o = 3, . = background' (quote a space, comma or '=':"
                " ' ' = background)"
            )
            raise ShapeError(message)
        character = match.group(1) or match.group(2) or match.group(3)
        value = match.group(4)
        level = value.isdigit() and value.isascii() and int(value) >= 1
        entries.append((character, int(value) if level else legend_value(value, character, where)))
        position = match.end()
    if not entries:
        message = f"{where}: an empty legend; write e.g. 'legend: # = 2, . = background'"
        raise ShapeError(message)
    return entries


def _header_legend(
    lines: list[str], name: str
) -> tuple[int, tuple[tuple[str, LegendValue], ...] | None]:
    """How many header lines the file starts with, and the legend they give (None: none)."""
    legend: dict[str, LegendValue] = {}
    count = 0
    while count < len(lines) and lines[count].startswith(LEGEND_PREFIX):
        where = f"{name} line {count + 1}"
        for character, value in parse_legend_line(lines[count][len(LEGEND_PREFIX) :], where):
            if character in legend:
                message = f"{where}: the legend gives {character!r} twice; give it once"
                raise ShapeError(message)
            legend[character] = value
        count += 1
    return count, (tuple(sorted(legend.items())) if legend else None)


def _rows(lines: list[str], name: str, first_line: int) -> tuple[str, ...]:
    """The rows of a grid, trailing empty lines dropped; tabs, late legends and no rows refused.
    Lines of spaces are kept: whether they are rows depends on the legend (`rows_for`)."""
    while lines and not lines[-1]:
        lines.pop()
    _check_not_empty(lines, name)
    for number, line in enumerate(lines, first_line):
        if "\t" in line:
            column = line.index("\t") + 1
            message = f"{name} line {number}, column {column}: a tab; use one character a cell"
            raise ShapeError(message)
        if line.startswith(LEGEND_PREFIX):
            message = f"{name} line {number}: legend lines come before the grid's rows"
            raise ShapeError(message)
    return tuple(lines)


def _check_not_empty(lines: Sequence[str], name: str) -> None:
    if not lines:
        message = f"{name}: the grid is empty; write one character a cell, one line a row"
        raise ShapeError(message)


def rows_for(lines: tuple[str, ...], legend: Mapping[str, Level], name: str) -> tuple[str, ...]:
    """The rows under `legend`: trailing lines of blanks are no rows (an editor may add or
    trim them) unless the legend gives a space a level, where they are rows of that level."""
    rows = list(lines)
    if legend.get(" ", BACKGROUND) == BACKGROUND:
        while rows and not rows[-1].strip():
            rows.pop()
    _check_not_empty(rows, name)
    return tuple(rows)


def grid_lines(text: str, name: str) -> tuple[str, ...]:
    """The rows of a grid text without a legend; tabs and empty grids refused."""
    return _rows(text.replace("\r\n", "\n").split("\n"), name, 1)


def parse_grid_file(text: str, name: str) -> GridFile:
    """A grid file's text: optional 'legend:' header lines, then the rows."""
    lines = text.replace("\r\n", "\n").split("\n")
    count, legend = _header_legend(lines, name)
    return GridFile(_rows(lines[count:], name, count + 1), count + 1, legend)


def read_grid_file(path: Path) -> GridFile:
    data = read_limited(path, MAX_BYTES, "ASCII grid")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        message = f"{path}: not UTF-8 text (byte {error.start + 1}); save the grid as UTF-8"
        raise ShapeError(message) from None
    return parse_grid_file(text.removeprefix("\ufeff"), str(path))


def grid_block(
    lines: tuple[str, ...],
    name: str,
    legend: Mapping[str, Level],
    levels: int,
    background: int,
    first_line: int = 1,
) -> tuple[Grid, Mask]:
    """(ranks, in_shape) of the block itself, every character looked up in the legend.

    The block is as wide as the longest line; the cells past a shorter line's end
    are background.
    """
    width = max(len(line) for line in lines)
    ranks = np.full((len(lines), width), background, dtype=np.int64)
    shape = np.zeros(ranks.shape, dtype=np.bool_)
    for row, line in enumerate(lines):
        for column, character in enumerate(line):
            value = legend.get(character)
            where = f"{name} line {row + first_line}, column {column + 1}"
            if value is None:
                known = " ".join(repr(key) for key in sorted(legend))
                message = f"{where}: {character!r} is not in the legend ({known})"
                raise ShapeError(message)
            if value == BACKGROUND:
                continue
            if not isinstance(value, int) or not 1 <= value <= levels:
                message = f"{where}: {character!r} stands for level {value}, outside 1..{levels}"
                raise ShapeError(message)
            ranks[row, column] = value
            shape[row, column] = True
    return ranks, shape


def grid_layer(
    lines: tuple[str, ...],
    name: str,
    legend: Mapping[str, Level],
    geometry: Geometry,
    levels: int,
    background: int,
    offset: Offset,
    first_line: int = 1,
) -> Layer:
    """The block placed on the grid (see module doc)."""
    lines = rows_for(lines, legend, name)
    block, in_shape = grid_block(lines, name, legend, levels, background, first_line)
    rows, columns = block.shape
    larger = (
        "an ASCII grid is not scaled: use a smaller --square (more cells) or a grid of"
        " fewer columns or rows"
    )
    hint = misfit_hint(columns, rows, geometry, larger)
    left, top = box_origin(columns, rows, geometry, offset, name, hint)
    ranks = np.full(geometry.shape, background, dtype=np.int64)
    drawn = np.zeros(geometry.shape, dtype=np.bool_)
    ranks[top : top + rows, left : left + columns] = block
    drawn[top : top + rows, left : left + columns] = in_shape
    return Layer(ranks=ranks, drawn=drawn)


def grid_file_layer(
    path: Path,
    legend: Mapping[str, LegendValue] | None,
    geometry: Geometry,
    levels: int,
    background: int,
    offset: Offset,
) -> Layer:
    """A grid file on the grid, in grey (its colours at levels by lightness)."""
    grid, found = grid_with_legend(path, legend)
    return grid_layer(
        grid.lines,
        str(path),
        grey_legend(found, levels),
        geometry,
        levels,
        background,
        offset,
        grid.first_line,
    )


def grid_with_legend(
    path: Path, legend: Mapping[str, LegendValue] | None
) -> tuple[GridFile, Mapping[str, LegendValue]]:
    """A grid file and the legend its rows are read by: `legend` (a preset's) overrides the
    file's, which overrides the default one."""
    grid = read_grid_file(path)
    if legend is None:
        legend = DEFAULT_LEGEND if grid.legend is None else dict(grid.legend)
    return grid, legend


def format_grid(ranks: Grid) -> str:
    """A rank grid as text in the default legend: one digit a cell, one line a row."""
    if ranks.size and (ranks.min() < 1 or ranks.max() > 9):
        message = f"ranks {ranks.min()}..{ranks.max()} cannot be written as digits 1..9"
        raise ShapeError(message)
    return "".join("".join(str(rank) for rank in row) + "\n" for row in ranks.tolist())


def parse_rank_grid(text: str, name: str, levels: int = 9) -> Grid:
    """A digits-only grid (as format_grid writes it) back to its ranks."""
    lines = rows_for(grid_lines(text, name), DEFAULT_LEGEND, name)
    ranks, in_shape = grid_block(lines, name, DEFAULT_LEGEND, levels, 1)
    if not in_shape.all():
        row, column = (int(i) + 1 for i in np.argwhere(~in_shape)[0])
        message = f"{name} line {row}, column {column}: not a digit 1..{levels}"
        raise ShapeError(message)
    return ranks
