"""Words to per-cell coverage: glyph outlines drawn onto fontTools' FreeTypePen.

The glyphs of a word are laid out along the baseline, scaled so that the
font's capital height spans ``letter_height`` cells, centred on the grid corner
at the crosshair, rasterised at ``SUPERSAMPLING`` pixels a cell and averaged
per cell. With the project's grid font at its natural size (cap height 10
cells) every glyph cell lands exactly on one grid cell, so coverage is 0 or 1.
A word larger than the grid is refused, naming the largest square at which it
would fit: the letter height is in cells, so a smaller square makes room.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from fontTools.pens.boundsPen import BoundsPen
from fontTools.pens.freetypePen import FreeTypePen
from fontTools.pens.transformPen import TransformPen
from fontTools.ttLib import TTFont, TTLibError

from .errors import FitError, FontError
from .fit import NO_OFFSET, Offset, box_origin
from .grid import Geometry
from .limits import letter_height_problem
from .sourcefile import read_limited

SUPERSAMPLING = 8
DEFAULT_LETTER_HEIGHT = 10.0
GRID_FONT_FILE = "AfterimageGrid.ttf"
# Far more than any font needs (large CJK fonts are 20-60 MiB), little enough to hold in memory.
MAX_FONT_BYTES = 128 * 1024 * 1024


@dataclass(frozen=True)
class Layout:
    """A word placed on the grid: the glyphs' offsets in font units and the scale."""

    glyphs: tuple[tuple[str, float], ...]  # (glyph name, x offset in font units)
    cells_per_unit: float
    left_cell: int
    top_cell: int
    bounds: tuple[float, float, float, float]  # ink box in font units: xmin, ymin, xmax, ymax


@dataclass(frozen=True)
class Misfit:
    """A word that needs more cells than the grid has; says at which square it would fit."""

    word: str
    columns: int  # cells the word needs
    rows: int
    letter_height: float
    geometry: Geometry
    offset: Offset

    def fits(self, square: int) -> bool:
        """Whether the word fits, centred and moved by the offset, at this square size."""
        geometry = Geometry(self.geometry.width, self.geometry.height, square)
        if self.columns > geometry.columns or self.rows > geometry.rows:
            return False
        try:
            box_origin(self.columns, self.rows, geometry, self.offset, self.word)
        except FitError:
            return False
        return True

    def largest_square(self) -> int | None:
        """The largest square below the present one at which the word fits; None if none does.

        The letter height is in cells, so a smaller square makes more of them
        at the same image size without changing the cells the word needs.
        """
        return next((m for m in range(self.geometry.square - 1, 0, -1) if self.fits(m)), None)

    def message(self, blur: int = 1) -> str:
        """The error, with the largest --square that fits; it must stay >= the blur (m >= n)."""
        g = self.geometry
        problem = (
            f"text {self.word!r} needs {self.columns} x {self.rows} cells (columns x rows) at"
            f" letter height {self.letter_height:g}, but the grid has {g.columns} x {g.rows}"
            f" ({g.width}x{g.height} px at square {g.square})"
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


class WordMisfitError(FitError):
    """A word larger than the grid; the message suggests a square, at least `blur` if it can."""

    def __init__(self, misfit: Misfit, blur: int = 1) -> None:
        super().__init__(misfit.message(blur))
        self.misfit = misfit


def grid_font_path() -> Path:
    """The project's own grid font, designed for coarse grids (fonts/AfterimageGrid.ttf)."""
    return Path(str(resources.files("afterimage_video.fonts") / GRID_FONT_FILE))


@lru_cache(maxsize=8)
def load_font(path: Path) -> TTFont:
    # fontTools reads the whole file into memory: read it here, bounded, so that a huge
    # file (or /dev/zero) is refused instead of exhausting memory.
    data = read_limited(path, MAX_FONT_BYTES, "font", FontError)
    try:
        return TTFont(io.BytesIO(data))
    except (OSError, TTLibError, AssertionError, ValueError) as error:
        message = f"{path}: not a readable TTF/OTF font ({error})"
        raise FontError(message) from None


def cap_height(font: TTFont, path: Path) -> float:
    """The capital height in font units: OS/2's value, or the height of 'H' where it is missing."""
    value = getattr(font.get("OS/2"), "sCapHeight", 0)
    if value and value > 0:
        return float(value)
    glyph_set = font.getGlyphSet()
    name = font.getBestCmap().get(ord("H"))
    if name is not None:
        pen = BoundsPen(glyph_set)
        glyph_set[name].draw(pen)
        if pen.bounds is not None:
            return float(pen.bounds[3])
    return float(font["head"].unitsPerEm) * 0.7


def glyph_run(word: str, font: TTFont, path: Path) -> tuple[tuple[str, float], ...]:
    """Glyph names with their pen positions along the baseline, in font units."""
    cmap = font.getBestCmap() or {}
    metrics = font["hmtx"].metrics
    x = 0.0
    run: list[tuple[str, float]] = []
    for character in word:
        name = cmap.get(ord(character))
        if name is None:
            message = f"{path}: the font has no glyph for {character!r} (in {word!r})"
            raise FontError(message)
        run.append((name, x))
        x += metrics[name][0]
    return tuple(run)


def _draw_run(run: tuple[tuple[str, float], ...], glyph_set: Any, pen: Any) -> None:
    for name, x in run:
        glyph_set[name].draw(TransformPen(pen, (1, 0, 0, 1, x, 0)))


def layout_word(
    word: str,
    geometry: Geometry,
    font_path: Path,
    letter_height: float,
    offset: Offset = NO_OFFSET,
) -> Layout:
    """Place a word centred on the crosshair, moved by `offset` cells; refuse one off the grid."""
    if not word.strip():
        message = "text is empty; give a word with --text"
        raise FitError(message)
    problem = letter_height_problem(letter_height)
    if problem is not None:
        message = f"letter height {problem}"
        raise FitError(message)
    font = load_font(font_path)
    run = glyph_run(word, font, font_path)
    bounds_pen = BoundsPen(font.getGlyphSet())
    _draw_run(run, font.getGlyphSet(), bounds_pen)
    if bounds_pen.bounds is None:
        message = f"text {word!r} draws no ink in {font_path.name}"
        raise FitError(message)
    xmin, ymin, xmax, ymax = bounds_pen.bounds
    cells_per_unit = letter_height / cap_height(font, font_path)
    # A hair of tolerance keeps exact grid-font widths (e.g. 22.0 cells) from rounding up.
    width = math.ceil((xmax - xmin) * cells_per_unit - 1e-9)
    height = math.ceil((ymax - ymin) * cells_per_unit - 1e-9)
    if width > geometry.columns or height > geometry.rows:
        raise WordMisfitError(Misfit(word, width, height, letter_height, geometry, offset))
    hint = "use a smaller --offset, a shorter word or a smaller --letter-height"
    left, top = box_origin(width, height, geometry, offset, f"text {word!r}", hint)
    return Layout(
        glyphs=run,
        cells_per_unit=cells_per_unit,
        left_cell=left,
        top_cell=top,
        bounds=(xmin, ymin, xmax, ymax),
    )


def word_coverage(
    word: str,
    geometry: Geometry,
    font_path: Path | None = None,
    letter_height: float = DEFAULT_LETTER_HEIGHT,
    offset: Offset = NO_OFFSET,
) -> np.ndarray[Any, np.dtype[np.float64]]:
    """Fraction of every cell that the word's ink covers, shape (rows, columns)."""
    path = font_path if font_path is not None else grid_font_path()
    layout = layout_word(word, geometry, path, letter_height, offset)
    font = load_font(path)
    glyph_set = font.getGlyphSet()
    pen = FreeTypePen(glyph_set)
    _draw_run(layout.glyphs, glyph_set, pen)
    xmin, _, _, ymax = layout.bounds
    pixels_per_unit = layout.cells_per_unit * SUPERSAMPLING
    rows, columns = geometry.shape
    # FreeType's bitmap has y up from its bottom row: the ink's top edge goes to top_cell.
    dx = layout.left_cell * SUPERSAMPLING - xmin * pixels_per_unit
    dy = (rows - layout.top_cell) * SUPERSAMPLING - ymax * pixels_per_unit
    transform = (pixels_per_unit, 0, 0, pixels_per_unit, dx, dy)
    fine = pen.array(
        width=columns * SUPERSAMPLING, height=rows * SUPERSAMPLING, transform=transform
    )
    cells = fine.reshape(rows, SUPERSAMPLING, columns, SUPERSAMPLING).mean(axis=(1, 3))
    return np.asarray(cells, dtype=np.float64)
