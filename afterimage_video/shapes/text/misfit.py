"""A word too large for the grid: the cells it needs, and the square at which it would fit.

Apart from :mod:`text` (and its fonts) so that a word's misfit can be described
without loading them (its error, WordMisfitError, is in errors.py).
"""

from __future__ import annotations

from dataclasses import dataclass

from afterimage_video.errors import FitError
from afterimage_video.grid import Geometry
from afterimage_video.printable import word_shown
from afterimage_video.shapes.fit import Offset, box_origin


@dataclass(frozen=True)
class Misfit:
    """A word that needs more cells than the grid has; says at which square it would fit."""

    word: str
    columns: int  # cells the word needs
    rows: int
    letter_height: float
    geometry: Geometry
    offset: Offset
    narrow: bool = False  # whether `columns` counts the word with its letters narrow

    def fits(self, square: int) -> bool:
        """Whether the word fits, centred and moved by the offset, at this square size."""
        geometry = Geometry(self.geometry.width, self.geometry.height, square)
        return box_fits(self.columns, self.rows, geometry, self.offset)

    def largest_square(self) -> int | None:
        """The largest square below the present one at which the word fits; None if none does.

        The letter height is in cells, so a smaller square makes more of them
        at the same image size without changing the cells the word needs.
        """
        return next((m for m in range(self.geometry.square - 1, 0, -1) if self.fits(m)), None)

    def message(self, blur: int = 1) -> str:
        """The error, with the largest --square that fits; it must stay >= the blur (m >= n)."""
        g = self.geometry
        narrow = " even with narrow letters" if self.narrow else ""
        problem = (
            f"text {word_shown(self.word)} needs {self.columns} x {self.rows} cells"
            " (columns x rows) at"
            f" letter height {self.letter_height:g}{narrow}, but the grid has"
            f" {g.columns} x {g.rows} ({g.width}x{g.height} px at square {g.square})"
        )
        square = self.largest_square()
        if square is None:
            advice = "use a shorter word, a smaller --letter-height or a larger --size"
            return f"{problem}, and even square 1 is too few cells: {advice}"
        cells = Geometry(g.width, g.height, square)
        advice = f"--square {square} ({cells.columns} x {cells.rows} cells)"
        if square < blur:
            advice += f" with --blur {square} or less (the blur is at most the square)"
        return f"{problem}: use {advice}, a shorter word or a smaller --letter-height"


def box_fits(columns: int, rows: int, geometry: Geometry, offset: Offset) -> bool:
    """Whether a box of cells, centred and moved by the offset, lies inside the grid."""
    if columns > geometry.columns or rows > geometry.rows:
        return False
    try:
        box_origin(columns, rows, geometry, offset, "")
    except FitError:
        return False
    return True
