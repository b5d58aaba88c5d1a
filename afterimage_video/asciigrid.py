"""ASCII grids: one character a cell, a legend mapping characters to ranks.

The file's lines are rows of cells, top row first. The default legend maps
the digits 1..9 to those ranks, and '.' and ' ' to the background (not part of
the shape); a legend of one's own maps single characters to ranks or to
``BACKGROUND``. Short lines are padded with background cells, trailing empty
lines ignored, so an editor that trims trailing spaces changes nothing. The
block is not scaled: it is centred on the crosshair (an odd extra column or
row falling right of / below it), moved by an offset, and must lie inside the
grid; cells around it are background. A file as large as the grid therefore
gives exactly its own ranks, which is what the golden test files rely on.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .errors import ShapeError
from .fit import Offset, box_origin, misfit_hint
from .grid import Geometry
from .layer import Grid, Layer, Mask
from .sourcefile import read_limited

MAX_BYTES = 1024 * 1024
BACKGROUND = "background"
LegendValue = int | str
DEFAULT_LEGEND: dict[str, LegendValue] = {str(rank): rank for rank in range(1, 10)} | {
    ".": BACKGROUND,
    " ": BACKGROUND,
}


def grid_lines(text: str, name: str) -> tuple[str, ...]:
    """The rows of a grid text, padded to one width; tabs and empty grids refused."""
    lines = text.replace("\r\n", "\n").split("\n")
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines:
        message = f"{name}: the grid is empty; write one character a cell, one line a row"
        raise ShapeError(message)
    for number, line in enumerate(lines, 1):
        if "\t" in line:
            column = line.index("\t") + 1
            message = f"{name} line {number}, column {column}: a tab; use one character a cell"
            raise ShapeError(message)
    width = max(len(line) for line in lines)
    return tuple(line.ljust(width) for line in lines)


def read_grid_file(path: Path) -> tuple[str, ...]:
    data = read_limited(path, MAX_BYTES, "ASCII grid")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        message = f"{path}: not UTF-8 text (byte {error.start + 1}); save the grid as UTF-8"
        raise ShapeError(message) from None
    return grid_lines(text, str(path))


def grid_block(
    lines: tuple[str, ...],
    name: str,
    legend: Mapping[str, LegendValue],
    levels: int,
    background: int,
) -> tuple[Grid, Mask]:
    """(ranks, in_shape) of the block itself, every character looked up in the legend."""
    ranks = np.full((len(lines), len(lines[0])), background, dtype=np.int64)
    shape = np.zeros(ranks.shape, dtype=np.bool_)
    for row, line in enumerate(lines):
        for column, character in enumerate(line):
            value = legend.get(character)
            where = f"{name} line {row + 1}, column {column + 1}"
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
    legend: Mapping[str, LegendValue],
    geometry: Geometry,
    levels: int,
    background: int,
    offset: Offset,
) -> Layer:
    """The block placed on the grid (see module doc)."""
    block, in_shape = grid_block(lines, name, legend, levels, background)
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


def format_grid(ranks: Grid) -> str:
    """A rank grid as text in the default legend: one digit a cell, one line a row."""
    if ranks.size and (ranks.min() < 1 or ranks.max() > 9):
        message = f"ranks {ranks.min()}..{ranks.max()} cannot be written as digits 1..9"
        raise ShapeError(message)
    return "".join("".join(str(rank) for rank in row) + "\n" for row in ranks.tolist())


def parse_rank_grid(text: str, name: str, levels: int = 9) -> Grid:
    """A digits-only grid (as format_grid writes it) back to its ranks."""
    lines = grid_lines(text, name)
    ranks, in_shape = grid_block(lines, name, DEFAULT_LEGEND, levels, 1)
    if not in_shape.all():
        row, column = (int(i) + 1 for i in np.argwhere(~in_shape)[0])
        message = f"{name} line {row}, column {column}: not a digit 1..{levels}"
        raise ShapeError(message)
    return ranks
