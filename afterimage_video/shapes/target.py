"""Shapes to target grids: one afterimage rank (1..|A|) per cell.

A target spec says what to show: a word, an SVG drawing, a bitmap, an ASCII
grid or a built-in pattern (optionally with a symbol over it).
:func:`target_grid` turns it into the int array the rule set encodes; each
kind's own module does the work. Coverage at or above one half puts a cell in
a shape, so a cell is drawn when most of it is ink.

Levels: a word is drawn at `level` (here by default the lightest, a_|A|) on
`background` (here by default the darkest, a_1); the pipeline first fills in
the levels not given for its rule set (:func:`properties.word_levels`). An
SVG's fills and a bitmap's greys pick levels by their lightness (see
:mod:`lightness`). Unless `background` says otherwise, an SVG lies on its
background rectangle's level or else on the best level none of its shapes
takes (:func:`lightness.free_background`), a bitmap on the level its edge shows
(:func:`bitmap.picture_background`), an ASCII grid on a_1. An SVG's `level`
draws every shape at that one level instead.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afterimage_video.arrays import Coverage, Grid
from afterimage_video.errors import FitError, ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.limits import DEFAULT_LETTER_HEIGHT
from afterimage_video.printable import word_shown
from afterimage_video.shapes.fit import NO_OFFSET, Offset, no_cell_hint, place_drawing
from afterimage_video.shapes.grids.patterns import Direction, PatternKind, overlay, pattern_ranks
from afterimage_video.shapes.layer import Layer, uniform_level
from afterimage_video.shapes.lightness import free_background, nearest_level, rgb_lightness

if TYPE_CHECKING:
    from afterimage_video.shapes.grids.asciigrid import LegendValue

# Each kind of shape brings its own readers (fontTools and FreeType for words and
# drawings, expat for SVG, Pillow for bitmaps): they are imported in the function that
# makes a layer of that kind, so a render loads only those of the kinds it draws.


COVERAGE_THRESHOLD = 0.5


@dataclass(frozen=True)
class TextTarget:
    """A word at one level on a background at another; None means the default level."""

    word: str
    font: Path | None = None
    letter_height: float = DEFAULT_LETTER_HEIGHT
    level: int | None = None  # None: chosen for the rule set (properties.word_levels)
    background: int | None = None
    offset: Offset = NO_OFFSET

    @property
    def label(self) -> str:
        return f"text {word_shown(self.word)}"


@dataclass(frozen=True)
class SvgTarget:
    """An SVG drawing; `fit` None fits the grid, N makes its larger side N cells."""

    path: Path
    fit: int | None = None
    offset: Offset = NO_OFFSET
    level: int | None = None  # every shape at this level; a background rect then counts for nothing
    background: int | None = None  # default: a background rectangle's, else a free level

    @property
    def label(self) -> str:
        return f"SVG {self.path}"


@dataclass(frozen=True)
class ImageTarget:
    """A bitmap; greys to the nearest level, or by |A| - 1 rising thresholds in [0, 1]."""

    path: Path
    fit: int | None = None
    offset: Offset = NO_OFFSET
    thresholds: tuple[float, ...] | None = None
    background: int | None = None  # default: the level its edge shows

    @property
    def label(self) -> str:
        return f"image {self.path}"


@dataclass(frozen=True)
class GridTarget:
    """An ASCII grid; `legend` pairs a character with a rank or BACKGROUND (default: digits)."""

    path: Path
    legend: tuple[tuple[str, LegendValue], ...] | None = None
    offset: Offset = NO_OFFSET
    background: int | None = None  # default: a_1

    @property
    def label(self) -> str:
        return f"grid {self.path}"


SymbolTarget = TextTarget | SvgTarget | ImageTarget | GridTarget


@dataclass(frozen=True)
class PatternTarget:
    """A built-in pattern cycling through `levels` (default a_1 and a_|A|), or through
    `colours` (CSS colours, each at its nearest level: by lightness in grey, channel by
    channel in colour), maybe with a symbol."""

    kind: PatternKind
    period: int = 1
    direction: Direction = "vertical"
    levels: tuple[int, ...] | None = None
    symbol: SymbolTarget | None = None
    colours: tuple[str, ...] | None = None

    @property
    def label(self) -> str:
        return f"pattern {self.kind}"


TargetSpec = TextTarget | SvgTarget | ImageTarget | GridTarget | PatternTarget


def target_files(spec: TargetSpec) -> Iterator[tuple[str, Path]]:
    """The files a target names, each with the key a preset gives it by: a text's font (not
    the grid font, which it names by naming none), a drawing, a bitmap, a grid, a symbol's."""
    if isinstance(spec, TextTarget) and spec.font is not None:
        yield "font", spec.font
    elif isinstance(spec, SvgTarget):
        yield "svg", spec.path
    elif isinstance(spec, ImageTarget):
        yield "image", spec.path
    elif isinstance(spec, GridTarget):
        yield "grid", spec.path
    elif isinstance(spec, PatternTarget) and spec.symbol is not None:
        for key, path in target_files(spec.symbol):
            yield f"symbol {key}", path


def checked_thresholds(values: list[float], what: str) -> tuple[float, ...]:
    """Thresholds must rise strictly and lie in [0, 1]."""
    if any(not 0 <= v <= 1 for v in values) or any(a >= b for a, b in itertools.pairwise(values)):
        message = f"{what}: {values} must rise strictly and lie in [0, 1]"
        raise ShapeError(message)
    return tuple(values)


def checked_level(value: int | None, default: int, levels: int, what: str) -> int:
    level = default if value is None else value
    if not 1 <= level <= levels:
        message = f"{what} level {level} is outside 1..{levels}, the rule set's levels"
        raise ShapeError(message)
    return level


def coverage_to_ranks(coverage: Coverage, level: int, background: int) -> Grid:
    """Cells mostly covered get `level`, the others `background`."""
    inside = coverage >= COVERAGE_THRESHOLD
    return np.where(inside, level, background).astype(np.int64)


def _text_layer(spec: TextTarget, geometry: Geometry, levels: int) -> Layer:
    level = checked_level(spec.level, levels, levels, f"{spec.label}:")
    background = checked_level(spec.background, 1, levels, f"{spec.label}: background")
    if level == background:
        message = f"{spec.label}: the word and its background are both at level {level}"
        raise ShapeError(message)
    from afterimage_video.shapes.text.text import grid_font_path, layout_coverage, layout_word

    font = spec.font if spec.font is not None else grid_font_path()
    layout = layout_word(spec.word, geometry, font, spec.letter_height, spec.offset)
    coverage = layout_coverage(layout, geometry, font)
    grid = coverage_to_ranks(coverage, level, background)
    if not np.any(grid == level):
        message = f"{spec.label} covers no cell at this square size; use a larger letter height"
        raise ShapeError(message)
    drawn = coverage >= COVERAGE_THRESHOLD
    notes = tuple(
        note
        for note in (layout.note(spec.word), _legibility(spec, layout, font, coverage, drawn))
        if note is not None
    )
    return Layer(ranks=grid, drawn=drawn, notes=notes)


def _legibility(spec: TextTarget, layout: Any, font: Path, coverage: Any, drawn: Any) -> str | None:
    """A note where the word lost letters or most of its ink on the grid (see legibility)."""
    from afterimage_video.shapes.text.legibility import legibility_note, vanished_letters
    from afterimage_video.shapes.text.text import font_face

    face = font_face(font)
    origin = (layout.bounds[0], layout.left_cell)
    # A shaped word's glyphs are not one a letter (ligatures, right to left): its ink counts.
    lost = (
        []
        if layout.shaped
        else vanished_letters(
            spec.word, layout.glyphs, face.ink_box, origin, layout.cells_per_unit, drawn
        )
    )
    return legibility_note(spec.word, spec.letter_height, font.name, coverage, drawn, lost)


def _svg_layer(spec: SvgTarget, geometry: Geometry, levels: int, order: Sequence[int]) -> Layer:
    from afterimage_video.shapes.raster.paint import paint_cells
    from afterimage_video.shapes.raster.raster import union_bounds
    from afterimage_video.shapes.svg.drawing import read_svg

    drawing = read_svg(spec.path)
    if not drawing.paints:
        message = (
            f"{spec.label} draws nothing: no shape has a fill or stroke (or all are hidden,"
            " or the only shape is the background rectangle)"
        )
        raise FitError(message)
    paints = [
        (paint.outline, spec.level or nearest_level(paint.lightness, levels))
        for paint in drawing.paints
    ]
    if drawing.canvas is not None and spec.level is None:
        default = nearest_level(drawing.canvas, levels)
    else:
        default = free_background(order, {level for _, level in paints})
    background = checked_level(spec.background, default, levels, f"{spec.label}: background")
    if spec.level is not None:
        level = checked_level(spec.level, 1, levels, f"{spec.label}:")
        if level == background:
            message = f"{spec.label}: the shapes and their background are both at level {level}"
            raise ShapeError(message)
    bounds = union_bounds(outline.bounds for outline, _ in paints)
    if bounds is None:
        message = f"{spec.label} draws nothing: its shapes have no outline"
        raise FitError(message)
    placement = place_drawing(bounds, geometry, spec.fit, spec.offset, spec.label)
    layer = paint_cells(paints, placement, geometry, levels, background, spec.label)
    if not layer.drawn.any():
        message = f"{spec.label} covers no cell: {no_cell_hint(spec.fit)}"
        raise FitError(message)
    return layer


def _image_layer(spec: ImageTarget, geometry: Geometry, levels: int, order: Sequence[int]) -> Layer:
    from afterimage_video.shapes.bitmap.bitmap import (
        cell_levels,
        picture_background,
        picture_cells,
        read_picture,
    )

    if spec.thresholds is not None and len(spec.thresholds) != levels - 1:
        message = (
            f"{spec.label}: {len(spec.thresholds)} thresholds given, but the rule set's"
            f" {levels} levels need {levels - 1}"
        )
        raise ShapeError(message)
    what = f"{spec.label}: background"
    if spec.background is not None:  # checked before the image is read
        checked_level(spec.background, 1, levels, what)
    cells = picture_cells(read_picture(spec.path), geometry, spec.fit, spec.offset)
    default = picture_background(cells, levels, order, spec.thresholds)
    background = checked_level(spec.background, default, levels, what)
    return cell_levels(cells, levels, background, spec.thresholds)


def _grid_layer(spec: GridTarget, geometry: Geometry, levels: int) -> Layer:
    background = checked_level(spec.background, 1, levels, f"{spec.label}: background")
    legend = None if spec.legend is None else dict(spec.legend)
    from afterimage_video.shapes.grids.asciigrid import grid_file_layer  # grid files only: TOML

    return grid_file_layer(spec.path, legend, geometry, levels, background, spec.offset)


def _pattern_layer(
    spec: PatternTarget, geometry: Geometry, levels: int, order: Sequence[int]
) -> Layer:
    default = (1,) if spec.kind == "solid" else (1, levels)
    cycle = default if spec.levels is None else spec.levels
    if spec.colours is not None:
        cycle = grey_pattern_levels(spec, levels)
    for level in cycle:
        checked_level(level, 1, levels, f"{spec.label}:")
    ranks = pattern_ranks(spec.kind, geometry, spec.period, spec.direction, cycle)
    notes: tuple[str, ...] = ()
    if spec.symbol is not None:
        symbol = target_layer(spec.symbol, geometry, levels, order)
        ranks, notes = overlay(ranks, symbol), symbol.notes
    return Layer(ranks=ranks, drawn=np.ones(geometry.shape, dtype=np.bool_), notes=notes)


def grey_pattern_levels(spec: PatternTarget, levels: int) -> tuple[int, ...]:
    """A pattern's colours in grey: each lightness at its nearest level, as an SVG fill's."""
    from afterimage_video.shapes.svg.csscolour import css_colour

    colours = spec.colours or ()
    return tuple(nearest_level(rgb_lightness(*css_colour(c, spec.label)), levels) for c in colours)


def target_layer(
    spec: TargetSpec, geometry: Geometry, levels: int, order: Sequence[int] | None = None
) -> Layer:
    """A target's ranks and drawn cells, shape (rows, columns). `order` ranks the levels as
    backgrounds, best first (:func:`properties.background_order`; default a_1, a_2, ...)."""
    order = tuple(range(1, levels + 1)) if order is None else order
    if isinstance(spec, TextTarget):
        return _text_layer(spec, geometry, levels)
    if isinstance(spec, SvgTarget):
        return _svg_layer(spec, geometry, levels, order)
    if isinstance(spec, ImageTarget):
        return _image_layer(spec, geometry, levels, order)
    if isinstance(spec, GridTarget):
        return _grid_layer(spec, geometry, levels)
    return _pattern_layer(spec, geometry, levels, order)


def target_grid(
    spec: TargetSpec, geometry: Geometry, levels: int, order: Sequence[int] | None = None
) -> Grid:
    """The rank of every cell for one target, shape (rows, columns)."""
    return checked_layer(spec, geometry, levels, order).ranks


def checked_layer(
    spec: TargetSpec, geometry: Geometry, levels: int, order: Sequence[int] | None = None
) -> Layer:
    """A target's layer, refused if it would show nothing.

    A drawing, bitmap or grid file that comes out as one level everywhere
    would show nothing, so it is refused; a pattern may be uniform on purpose
    (the paper's all-a1 and all-a2 test patterns: ``solid:LEVEL``).
    """
    layer = target_layer(spec, geometry, levels, order)
    ranks = layer.ranks
    only = uniform_level(ranks)
    if only is not None and isinstance(spec, SvgTarget | ImageTarget | GridTarget):
        message = (
            f"{spec.label}: every cell is at level {only}, so nothing would show: its"
            f" {_UNIFORM_CAUSE[type(spec)]}; give another background level"
            " (--background-level, or 'background' in a preset) or "
            + _UNIFORM_CAUSE_FIX[type(spec)]
        )
        raise ShapeError(message)
    return layer


_UNIFORM_CAUSE = {
    SvgTarget: "fills map to the background level",
    ImageTarget: "greys map to the background level",
    GridTarget: "characters all stand for the background's level (in grey a legend colour"
    " stands for the level its lightness is nearest; --channels rgb draws it in colour)",
}
_UNIFORM_CAUSE_FIX = {
    SvgTarget: "lighter or darker colours",
    ImageTarget: "lighter or darker colours",
    GridTarget: "other levels in the grid (--pattern solid:LEVEL is one level on purpose)",
}
