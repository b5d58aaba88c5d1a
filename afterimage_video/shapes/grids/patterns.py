"""Built-in regular patterns, and a symbol laid over one (Video Examples I and II).

Patterns are counted in cells from the grid corner at the crosshair, so a
checkerboard square or a stripe always starts there, whatever the image size.
They cycle through their levels: a checkerboard of period p alternates
squares of p x p cells, stripes alternate bands p cells wide (vertical stripes
are columns, horizontal ones rows), a solid pattern is one level everywhere
(the paper's all-a1 and all-a2 test patterns, Section 2.4.1). With more than
two levels the cycle runs a_levels[0], a_levels[1], ... along each direction.

A symbol over a pattern keeps the symbol's ranks wherever the symbol is drawn
and the pattern's everywhere else.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal, TypeGuard, get_args

import numpy as np

from afterimage_video.arrays import Grid
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.layer import Layer

PatternKind = Literal["checkerboard", "stripes", "solid"]
Direction = Literal["vertical", "horizontal"]
PATTERNS: tuple[PatternKind, ...] = get_args(PatternKind)
DIRECTIONS: tuple[Direction, ...] = get_args(Direction)


def is_pattern_kind(name: object) -> TypeGuard[PatternKind]:
    """Whether `name` is a built-in pattern's name."""
    return name in PATTERNS


def is_direction(name: object) -> TypeGuard[Direction]:
    """Whether `name` is a stripes direction."""
    return name in DIRECTIONS


def _cell_indices(geometry: Geometry) -> tuple[np.ndarray, np.ndarray]:
    """(row, column) of every cell counted from the cell below and right of the crosshair."""
    rows = np.arange(geometry.rows)[:, None] - geometry.rows_above
    columns = np.arange(geometry.columns)[None, :] - geometry.columns_left
    return rows, columns


def pattern_ranks(
    kind: PatternKind,
    geometry: Geometry,
    period: int,
    direction: Direction,
    levels: Sequence[int],
) -> Grid:
    """The rank of every cell of a built-in pattern."""
    if period < 1:
        message = f"pattern {kind}: period {period} must be a whole number of cells >= 1"
        raise ShapeError(message)
    rows, columns = _cell_indices(geometry)
    if kind == "checkerboard":
        phase = rows // period + columns // period
    elif kind == "stripes":
        if direction not in DIRECTIONS:
            choices = ", ".join(DIRECTIONS)
            message = f"pattern stripes: direction {direction!r}; use one of {choices}"
            raise ShapeError(message)
        phase = columns // period if direction == "vertical" else rows // period
    elif kind == "solid":
        phase = rows * 0 + columns * 0
    else:
        message = f"unknown pattern {kind!r}; use one of {', '.join(PATTERNS)}"
        raise ShapeError(message)
    cycle = np.asarray(levels, dtype=np.int64)
    grid = cycle[np.broadcast_to(phase, geometry.shape) % len(cycle)]
    return np.ascontiguousarray(grid, dtype=np.int64)


def overlay(pattern: Grid, symbol: Layer) -> Grid:
    """The symbol's ranks where it is drawn, the pattern's elsewhere."""
    return np.where(symbol.drawn, symbol.ranks, pattern).astype(np.int64)
