"""Grid geometry: how m x m-pixel cells lie on the image (Section 2.2).

The image centre, where the crosshair's hairlines cross, sits on a grid
corner, so a shape centred on the grid is centred on the fixation point.
Cells cut by the image border are kept: they carry a level like any other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import InputError


@dataclass(frozen=True)
class Geometry:
    """Image size in pixels and square size m; everything else is derived."""

    width: int = 800
    height: int = 600
    square: int = 25

    def __post_init__(self) -> None:
        for label, value in (("width", self.width), ("height", self.height)):
            if value < 16:
                message = f"image {label} {value} is too small; it must be at least 16 px"
                raise InputError(message)
        if self.square < 1:
            message = f"square size {self.square} must be at least 1 px"
            raise InputError(message)

    @property
    def centre(self) -> tuple[int, int]:
        """(x, y) of the pixel the hairlines cross on; also the grid corner left of and above it."""
        return self.width // 2, self.height // 2

    @property
    def columns_left(self) -> int:
        return math.ceil(self.centre[0] / self.square)

    @property
    def rows_above(self) -> int:
        return math.ceil(self.centre[1] / self.square)

    @property
    def columns(self) -> int:
        right = math.ceil((self.width - self.centre[0]) / self.square)
        return self.columns_left + right

    @property
    def rows(self) -> int:
        below = math.ceil((self.height - self.centre[1]) / self.square)
        return self.rows_above + below

    @property
    def origin(self) -> tuple[int, int]:
        """Pixel (x, y) of cell (0, 0)'s top-left corner; negative where the border cuts it."""
        return (
            self.centre[0] - self.columns_left * self.square,
            self.centre[1] - self.rows_above * self.square,
        )

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) of the cell grid, numpy's order."""
        return self.rows, self.columns


def parse_size(text: str) -> tuple[int, int]:
    """'800x600' -> (800, 600)."""
    width, separator, height = text.lower().partition("x")
    if not separator or not width.isdigit() or not height.isdigit():
        message = f"size {text!r} is not of the form WIDTHxHEIGHT, e.g. 800x600"
        raise InputError(message)
    return int(width), int(height)
