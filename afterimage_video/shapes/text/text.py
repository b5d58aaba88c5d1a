"""Words to per-cell coverage: glyph outlines drawn onto fontTools' FreeTypePen.

The glyphs of a word are laid out along the baseline, scaled so that the
font's capital height spans ``letter_height`` cells, centred on the grid corner
at the crosshair, rasterised at ``SUPERSAMPLING`` pixels a cell and averaged
per cell. With the project's grid font at its natural size (cap height 10
cells) every glyph cell lands exactly on one grid cell, so coverage is 0 or 1.
A word wider than the grid in its regular glyphs gets narrow alternates (a
font's ``X.narrow`` glyphs, unencoded; the grid font has one for every letter
and digit wider than 4 cells) in place of as few of its letters as make it fit,
and a note says so. A word that does not fit even with every letter narrow is
refused, naming the largest square at which it would fit: the letter height is
in cells, so a smaller square makes room.

The layout reads a font through a face: fontTools' for any font, or for the
grid font its table of cells (:mod:`afterimage_video.shapes.text.cellface`), which
needs neither fontTools nor FreeType where its cells land on whole grid cells.
"""

from __future__ import annotations

import importlib.util
import math
from collections.abc import Callable
from contextlib import AbstractContextManager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from afterimage_video.arrays import Coverage
from afterimage_video.errors import FitError, FontError, WordMisfitError
from afterimage_video.grid import Geometry
from afterimage_video.limits import DEFAULT_LETTER_HEIGHT, letter_height_problem
from afterimage_video.printable import word_shown
from afterimage_video.shapes.fit import NO_OFFSET, SUPERSAMPLING, Offset, box_origin
from afterimage_video.shapes.text.cellface import Box, CellFace, cell_face, stamped_coverage
from afterimage_video.shapes.text.misfit import Misfit, box_fits
from afterimage_video.sourcefile import read_limited

# fontTools and FreeType load only where a font is read by them (see font_face).
if TYPE_CHECKING:
    from fontTools.ttLib import TTFont

GRID_FONT_FILE = "AfterimageGrid.ttf"
# Far more than any font needs (large CJK fonts are 20-60 MiB), little enough to hold in memory.
MAX_FONT_BYTES = 128 * 1024 * 1024
NARROW_SUFFIX = ".narrow"
OFF_GRID_HINT = "use a smaller --offset, a shorter word or a smaller --letter-height"

# Which letters go narrow first when several save the same width: the grid
# font's alternates ranked by the share of their ink in strokes 2 cells thick,
# most first (f, s, E, T, 3 ... keep every stroke 2 thick; m and w have two
# 1-cell sides), so that a word gets as few thin strokes as it can: Section 3.1
# of the paper found 1-cell lines hard to read in the afterimage. Characters not
# listed come after these; equal letters go left to right. Any other font with
# X.narrow glyphs is narrowed in the same order.
NARROWING_ORDER = "357ACDEFGKLTYZfrsz2JvxaeVXPSg69bdpqBQ84NokyOhR0MnuHUWmw"

Run = tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Layout:
    """A word placed on the grid: the glyphs' offsets in font units and the scale."""

    glyphs: Run  # (glyph name, x offset in font units)
    cells_per_unit: float
    left_cell: int
    top_cell: int
    bounds: Box  # ink box in font units: xmin, ymin, xmax, ymax
    narrowed: tuple[int, ...] = ()  # positions in the word of the letters drawn narrow
    regular_columns: int = 0  # the columns the word takes in its regular glyphs
    shaped: bool = False  # laid out as HarfBuzz shaped it: glyphs are not one a letter

    def note(self, word: str) -> str | None:
        """What the user is told when letters were narrowed to fit the word; None if none."""
        if not self.narrowed:
            return None
        letters = ", ".join(word[i] for i in self.narrowed)
        return (
            f"text {word_shown(word)}: {_letters(len(self.narrowed))} ({letters}) drawn"
            f" narrow to fit the grid; in regular letters it needs {self.regular_columns} columns"
        )


def _letters(count: int) -> str:
    return f"{count} {'letter' if count == 1 else 'letters'}"


def grid_font_path() -> Path:
    """The project's own grid font, designed for coarse grids (fonts/AfterimageGrid.ttf)."""
    # Beside the fonts package's own file: importlib.resources would load zipfile and more
    # for a package that pip always installs as a folder.
    spec = importlib.util.find_spec("afterimage_video.fonts")
    if spec is None or spec.origin is None:  # cannot happen in an installed package
        raise FontError("the package's fonts folder is missing; reinstall afterimage-video")
    return Path(spec.origin).parent / GRID_FONT_FILE


@lru_cache(maxsize=8)
def load_font(reference: Path) -> TTFont:
    """The font at `reference`: a file, or FILE#N for font N of a collection (see fontfile)."""
    from afterimage_video.shapes.text.fontfile import parse_font, split_reference

    # fontTools reads the whole file into memory: read it here, bounded, so that a huge
    # file is refused instead of exhausting memory.
    path, number = split_reference(reference)
    data = read_limited(path, MAX_FONT_BYTES, "font", FontError)
    return parse_font(data, reference, number)


class Face(Protocol):
    """What the layout reads of a font (an OutlineFace or a CellFace)."""

    @property
    def cap_height(self) -> float:
        """The capital height in font units, which a letter height scales to."""

    def glyph(self, character: str) -> str | None:
        """The character map's glyph for the character, if any."""

    def has(self, name: str) -> bool:
        """Whether the font has a glyph of this name."""

    def advance(self, name: str) -> float:
        """The glyph's advance in font units."""

    def ink_box(self, name: str) -> Box | None:
        """The glyph's ink box in font units; None for one without ink."""

    def plain(self, word: str) -> bool:
        """Whether shaping would leave the word as the character map gives it."""

    def reading(self) -> AbstractContextManager[None]:
        """A context that turns errors of damaged font data into a FontError."""


class OutlineFace:
    """A font as fontTools reads it, its ink boxes measured once each."""

    def __init__(self, font: TTFont, path: Path) -> None:
        self.font = font
        self.path = path
        self._metrics = font["hmtx"].metrics
        self._cmap = font.getBestCmap() or {}
        self._glyph_set = font.getGlyphSet()
        self._boxes: dict[str, Box | None] = {}
        self.cap_height = cap_height(font, path)

    def glyph(self, character: str) -> str | None:
        name = self._cmap.get(ord(character))
        return None if name is None else str(name)

    def has(self, name: str) -> bool:
        return name in self._metrics

    def advance(self, name: str) -> float:
        return float(self._metrics[name][0])

    def ink_box(self, name: str) -> Box | None:
        if name not in self._boxes:
            from fontTools.pens.boundsPen import BoundsPen

            pen = BoundsPen(self._glyph_set)
            self._glyph_set[name].draw(pen)
            self._boxes[name] = pen.bounds
        return self._boxes[name]

    def plain(self, word: str) -> bool:
        return plain_word(word, self.font)

    def reading(self) -> AbstractContextManager[None]:
        from afterimage_video.shapes.text.fontfile import font_data

        return font_data(self.path)


@lru_cache(maxsize=8)
def font_face(reference: Path) -> Face:
    """The font's face: the grid font's table of cells where it matches the font (no
    fontTools to load), else what fontTools reads."""
    if reference == grid_font_path():
        cells = cell_face(reference)
        if cells is not None:
            return cells
    from afterimage_video.shapes.text.fontfile import font_data

    with font_data(reference):
        return OutlineFace(load_font(reference), reference)


def cap_height(font: TTFont, path: Path) -> float:
    """The capital height in font units: OS/2's value, or the height of 'H' where it is missing."""
    value = getattr(font.get("OS/2"), "sCapHeight", 0)
    if value and value > 0:
        return float(value)
    glyph_set = font.getGlyphSet()
    name = font.getBestCmap().get(ord("H"))
    if name is not None:
        from fontTools.pens.boundsPen import BoundsPen

        pen = BoundsPen(glyph_set)
        glyph_set[name].draw(pen)
        if pen.bounds is not None:
            return float(pen.bounds[3])
    return float(font["head"].unitsPerEm) * 0.7


def glyph_names(word: str, face: Face, path: Path) -> tuple[str, ...]:
    """The font's glyph for every character of the word, by the character map."""
    names = []
    for character in word:
        name = face.glyph(character)
        if name is None:
            message = f"{path}: the font has no glyph for {character!r} (in {word_shown(word)})"
            raise FontError(message)
        names.append(name)
    return tuple(names)


def glyph_run(names: tuple[str, ...], face: Face) -> Run:
    """Glyph names with their pen positions along the baseline, in font units."""
    x = 0.0
    run: list[tuple[str, float]] = []
    for name in names:
        run.append((name, x))
        x += face.advance(name)
    return tuple(run)


def _rank(character: str) -> int:
    found = NARROWING_ORDER.find(character)
    return len(NARROWING_ORDER) if found < 0 else found


def narrowing_order(word: str, names: tuple[str, ...], face: Face) -> tuple[int, ...]:
    """Positions of the letters whose alternate narrows the word, in the order they go narrow.

    The greatest saving goes first (m and w save two columns), so the fewest
    letters change; equal savings go by NARROWING_ORDER, then left to right.
    """
    savings = ink_savings(names, face)
    return tuple(sorted(savings, key=lambda i: (-savings[i], _rank(word[i]), i)))


def ink_savings(names: tuple[str, ...], face: Face) -> dict[int, float]:
    """How much narrower the word's ink gets, in font units, with each letter alone narrow.

    The ink spans from the first inked glyph's left edge to the last one's
    right edge, so a letter between them saves the difference of its advances,
    the first one also what its ink's left edge moves, and the last one only
    what its ink's right edge moves: its advance then only spaces nothing.
    Letters outside (a narrow space before the first ink) save nothing, and
    those that save nothing are left out: narrowing them would change a letter
    for no room. With these savings additive, the best k letters are the k that
    save most; layout measures the real fit anyway (a font with overhanging ink
    may differ a little).
    """
    inked = [i for i, name in enumerate(names) if face.ink_box(name) is not None]
    savings = {}
    for i, name in enumerate(names):
        narrow = name + NARROW_SUFFIX
        if not inked or not face.has(narrow) or not inked[0] <= i <= inked[-1]:
            continue
        regular_box, narrow_box = face.ink_box(name), face.ink_box(narrow)
        saving = 0.0 if i == inked[-1] else face.advance(name) - face.advance(narrow)
        if i in (inked[0], inked[-1]):
            if regular_box is None or narrow_box is None:
                continue
            if i == inked[0]:
                saving += narrow_box[0] - regular_box[0]
            if i == inked[-1]:
                saving += regular_box[2] - narrow_box[2]
        if saving > 0:
            savings[i] = saving
    return savings


def narrowed(names: tuple[str, ...], positions: tuple[int, ...]) -> tuple[str, ...]:
    """The names with the narrow alternate at the given positions."""
    chosen = frozenset(positions)  # a set: a long word would otherwise cost n x k
    return tuple(n + NARROW_SUFFIX if i in chosen else n for i, n in enumerate(names))


def run_box(face: Face, run: Run) -> Box | None:
    """The ink box of a whole run; None when it draws no ink (spaces only)."""
    placed = [
        (box[0] + x, box[1], box[2] + x, box[3])
        for name, x in run
        if (box := face.ink_box(name)) is not None
    ]
    if not placed:
        return None
    xmins, ymins, xmaxs, ymaxs = zip(*placed, strict=True)
    return min(xmins), min(ymins), max(xmaxs), max(ymaxs)


def box_cells(bounds: Box, cells_per_unit: float) -> tuple[int, int]:
    """Columns and rows of whole cells an ink box takes at this scale."""
    xmin, ymin, xmax, ymax = bounds
    # A hair of tolerance keeps exact grid-font widths (e.g. 22.0 cells) from rounding up.
    width = math.ceil((xmax - xmin) * cells_per_unit - 1e-9)
    height = math.ceil((ymax - ymin) * cells_per_unit - 1e-9)
    return width, height


def _check_word(word: str, letter_height: float) -> None:
    if not word.strip():
        message = "text is empty; give a word with --text"
        raise FitError(message)
    problem = letter_height_problem(letter_height)
    if problem is not None:
        message = f"letter height {problem}"
        raise FitError(message)


@dataclass(frozen=True)
class _WordGlyphs:
    """A word's glyphs in one font at one scale, measured with any of its letters narrow."""

    face: Face
    names: tuple[str, ...]
    order: tuple[int, ...]  # the letters' positions in the order they go narrow
    cells_per_unit: float
    shaped: Run | None = None  # the run HarfBuzz gives where shaping changes it (see shaping)

    @classmethod
    def load(cls, word: str, font_path: Path, face: Face, letter_height: float) -> _WordGlyphs:
        names = glyph_names(word, face, font_path)
        cells_per_unit = letter_height / face.cap_height
        shaped = None if face.plain(word) else shaped_word(word, font_path, load_font(font_path))
        if shaped is not None:  # its glyphs are no longer one a letter: none goes narrow
            return cls(face, names, (), cells_per_unit, shaped)
        order = narrowing_order(word, names, face)
        return cls(face, names, order, cells_per_unit)

    def run(self, positions: tuple[int, ...]) -> Run:
        """The glyph run with the letters at `positions` narrow."""
        if self.shaped is not None:
            return self.shaped
        return glyph_run(narrowed(self.names, positions), self.face)

    def bounds(self, positions: tuple[int, ...]) -> Box | None:
        return run_box(self.face, self.run(positions))

    def cells(self, positions: tuple[int, ...]) -> tuple[int, int]:
        bounds = self.bounds(positions)
        return (0, 0) if bounds is None else box_cells(bounds, self.cells_per_unit)

    def narrow_to_fit(self, geometry: Geometry, offset: Offset) -> tuple[int, ...]:
        """The positions of the letters to draw narrow: the fewest that make the word fit, or
        every one that can be where even that is not enough."""
        fewest = fewest_narrow(self.cells, self.order, geometry, offset)
        return self.order if fewest is None else fewest


def plain_word(word: str, font: TTFont) -> bool:
    """Whether shaping would leave the word as the character map gives it: plain text in a
    font with no shaping tables."""
    return word.isascii() and "GSUB" not in font and "GPOS" not in font


def shaped_word(word: str, reference: Path, font: TTFont) -> Run | None:
    """The word's run as HarfBuzz shapes it, or None where shaping changes nothing (the grid
    font, plain Latin): that word keeps the layout that lets letters go narrow."""
    if plain_word(word, font):
        return None  # nothing to shape: spare HarfBuzz the work
    # Only here: loading HarfBuzz takes longer than laying out a plain word.
    from afterimage_video.shapes.text.fontfile import split_reference
    from afterimage_video.shapes.text.shaping import sfnt_data, shape

    path, number = split_reference(reference)
    data = read_limited(path, MAX_FONT_BYTES, "font", FontError)
    shaped = shape(word, sfnt_data(data, font), number or 0, font)
    return None if shaped.plain else shaped.run


def layout_word(
    word: str,
    geometry: Geometry,
    font_path: Path,
    letter_height: float,
    offset: Offset = NO_OFFSET,
) -> Layout:
    """Place a word centred on the crosshair, moved by `offset` cells; refuse one off the grid.

    A word that does not fit in its regular glyphs takes narrow alternates for
    the first k letters of `narrowing_order`, with k as small as fits; if even
    all of them do not fit, the error counts the word at its narrowest.
    """
    _check_word(word, letter_height)
    face = font_face(font_path)
    with face.reading():
        glyphs = _WordGlyphs.load(word, font_path, face, letter_height)
        regular = glyphs.bounds(())
    if regular is None:
        message = f"text {word_shown(word)} draws no ink in {font_path.name}"
        raise FitError(message)
    with face.reading():
        positions = glyphs.narrow_to_fit(geometry, offset)
        run = glyphs.run(positions)
        bounds = run_box(face, run) or regular
    width, height = box_cells(bounds, glyphs.cells_per_unit)
    if width > geometry.columns or height > geometry.rows:
        misfit = Misfit(word, width, height, letter_height, geometry, offset, bool(positions))
        raise WordMisfitError(misfit)
    # The box is off the grid only when every letter that can narrow did, and it counts
    # them narrow: say so, or the user sees fewer columns than docs/shapes.md gives the word.
    narrow = f" even with {_letters(len(positions))} narrow" if positions else ""
    what = f"text {word_shown(word)}{narrow}"
    left, top = box_origin(width, height, geometry, offset, what, OFF_GRID_HINT)
    return Layout(
        glyphs=run,
        cells_per_unit=glyphs.cells_per_unit,
        left_cell=left,
        top_cell=top,
        bounds=bounds,
        narrowed=tuple(sorted(positions)),
        shaped=glyphs.shaped is not None,
        regular_columns=box_cells(regular, glyphs.cells_per_unit)[0],
    )


def fewest_narrow(
    cells_with: Callable[[tuple[int, ...]], tuple[int, int]],
    order: tuple[int, ...],
    geometry: Geometry,
    offset: Offset,
) -> tuple[int, ...] | None:
    """The shortest start of `order` whose letters, narrow, make the word fit; None if none.

    `cells_with` gives the word's columns and rows with the letters at those
    positions narrow. Every letter of `order` narrows the word, so the longer
    the start the narrower the word: a binary search finds the shortest in
    log2(letters) measurements, and a word that does not fit at all costs one.
    """
    if not box_fits(*cells_with(order), geometry, offset):
        return None
    low, high = 0, len(order)  # order[:high] fits; every start shorter than low does not
    while low < high:
        middle = (low + high) // 2
        if box_fits(*cells_with(order[:middle]), geometry, offset):
            high = middle
        else:
            low = middle + 1
    return order[:high]


def word_coverage(
    word: str,
    geometry: Geometry,
    font_path: Path | None = None,
    letter_height: float = DEFAULT_LETTER_HEIGHT,
    offset: Offset = NO_OFFSET,
) -> Coverage:
    """Fraction of every cell that the word's ink covers, shape (rows, columns)."""
    path = font_path if font_path is not None else grid_font_path()
    layout = layout_word(word, geometry, path, letter_height, offset)
    return layout_coverage(layout, geometry, path)


def layout_coverage(layout: Layout, geometry: Geometry, path: Path) -> Coverage:
    """Fraction of every cell that a laid-out word's ink covers, shape (rows, columns).

    Only the word's box (and a cell around it) is rasterised, not the whole grid: at
    8192 x 8192 cells the grid's supersampled bitmap alone would take 4 GiB and more, and
    the word needs a tiny part of it. The box's samples are bounded (`check_samples`).
    A font drawn in cells whose cells land on whole grid cells is stamped instead
    (see cellface): FreeType would cover each of those cells wholly or not at all.
    """
    face = font_face(path)
    if isinstance(face, CellFace):
        span = face.grid_cells_per_glyph_cell(layout.cells_per_unit)
        origin = (layout.bounds[0], layout.bounds[3], layout.left_cell, layout.top_cell)
        if span is not None:
            stamped = stamped_coverage(face, layout.glyphs, origin, span, geometry.shape)
            if stamped is not None:
                return stamped
    return drawn_coverage(layout, geometry, path)


def drawn_coverage(layout: Layout, geometry: Geometry, path: Path) -> Coverage:
    """Fraction of every cell the word's ink covers, drawn by FreeType (see layout_coverage)."""
    from fontTools.pens.freetypePen import FreeTypePen
    from fontTools.pens.transformPen import TransformPen

    from afterimage_video.shapes.text.fontfile import font_data

    font = load_font(path)
    glyph_set = font.getGlyphSet()
    pen = FreeTypePen(glyph_set)
    with font_data(path):
        for name, x in layout.glyphs:
            glyph_set[name].draw(TransformPen(pen, (1, 0, 0, 1, x, 0)))
    xmin, _, _, ymax = layout.bounds
    pixels_per_unit = layout.cells_per_unit * SUPERSAMPLING
    rows, columns = geometry.shape
    width, height = box_cells(layout.bounds, layout.cells_per_unit)
    left, top = max(layout.left_cell - 1, 0), max(layout.top_cell - 1, 0)
    right = min(layout.left_cell + width + 1, columns)
    bottom = min(layout.top_cell + height + 1, rows)
    check_samples(right - left, bottom - top)
    # FreeType's bitmap has y up from its bottom row: the ink's top edge goes to top_cell.
    dx = (layout.left_cell - left) * SUPERSAMPLING - xmin * pixels_per_unit
    dy = (bottom - layout.top_cell) * SUPERSAMPLING - ymax * pixels_per_unit
    transform = (pixels_per_unit, 0, 0, pixels_per_unit, dx, dy)
    fine = pen.array(
        width=(right - left) * SUPERSAMPLING,
        height=(bottom - top) * SUPERSAMPLING,
        transform=transform,
    )
    box = fine.reshape(bottom - top, SUPERSAMPLING, right - left, SUPERSAMPLING).mean(axis=(1, 3))
    cells = np.zeros((rows, columns), dtype=np.float64)
    cells[top:bottom, left:right] = box
    return cells


# The supersampled bitmap of a word's box: FreeType's bytes and numpy's float copy take
# 9 bytes a sample, so 2**26 samples (a box of a million cells) are about 600 MB.
MAX_TEXT_SAMPLES = 2**26


def check_samples(columns: int, rows: int) -> None:
    """Refuse a word whose box needs more samples than MAX_TEXT_SAMPLES to rasterise."""
    samples = columns * rows * SUPERSAMPLING * SUPERSAMPLING
    if samples > MAX_TEXT_SAMPLES:
        message = (
            f"the word's box of {columns} x {rows} cells needs {samples:,} samples to draw"
            f" ({SUPERSAMPLING} x {SUPERSAMPLING} a cell), more than the {MAX_TEXT_SAMPLES:,}"
            " that keep its memory within about 600 MB; use a smaller --letter-height"
        )
        raise FitError(message)
