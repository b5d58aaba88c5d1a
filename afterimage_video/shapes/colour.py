"""Colour targets: each cell a colour, one afterimage level per channel.

A target colour (a CSS colour: ``--text-colour``, ``--background-colour``, an
SVG's fills and strokes, a PNG's pixels) is taken into the channels' basis
(:func:`afterimage_video.channels.from_display`) and each channel's value picks
that channel's nearest level, as a grey's lightness picks a grey level
(:func:`lightness.nearest_level`): level r of |A| stands for (r - 1) / (|A| - 1).
A colour that is no combination of levels is thereby mapped to the nearest one
that is, and a note names every colour that moved and those that became one.

Words: the word in the text colour (default white, the top level of every
channel) on the background colour (default black, a1 in every channel).
Drawings: each fill and stroke in its colour, on the background rectangle's, on
``--background-colour``, or else on black. Bitmaps: each cell's mean colour
(transparent pixels and the parts of a cell outside the picture counting as
the background colour). ASCII grids: each legend colour as an SVG's fill, each
level at that level in every channel, on the background level if one is
given, else on ``--background-colour``, else on black. Patterns: their
colours in turn, or their levels in every channel alike.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from afterimage_video.arrays import ColourGrid, Floats, Grid, Mask
from afterimage_video.channels import Basis, from_display, to_display
from afterimage_video.errors import FitError, ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.lightness import nearest_levels
from afterimage_video.shapes.svg.csscolour import css_colour
from afterimage_video.shapes.target import (
    GridTarget,
    ImageTarget,
    PatternTarget,
    SvgTarget,
    TargetSpec,
    TextTarget,
    checked_level,
    target_layer,
)

Ranks = tuple[int, int, int]
Levels = tuple[int, int, int]
RGB = tuple[float, float, float]  # sRGB on the 0..255 scale

WHITE: RGB = (255.0, 255.0, 255.0)
BLACK: RGB = (0.0, 0.0, 0.0)
# The eight corners of the sRGB cube by the names CSS gives them (lime is CSS's green).
CORNER_NAMES = {
    (0, 0, 0): "black",
    (255, 0, 0): "red",
    (0, 255, 0): "lime",
    (0, 0, 255): "blue",
    (255, 255, 0): "yellow",
    (0, 255, 255): "cyan",
    (255, 0, 255): "magenta",
    (255, 255, 255): "white",
}


@dataclass(frozen=True)
class TargetColours:
    """The colours of words and of the background; None: the defaults (see module doc)."""

    text: str | None = None
    background: str | None = None


def hex_colour(rgb: Sequence[float]) -> str:
    """'#rrggbb' of sRGB values on the 0..255 scale (rounded)."""
    red, green, blue = (min(max(round(v), 0), 255) for v in rgb)
    return f"#{red:02x}{green:02x}{blue:02x}"


def colour_name(rgb: Sequence[float]) -> str:
    """'red (#ff0000)' for a corner of the cube, else '#rrggbb'."""
    whole = tuple(min(max(round(v), 0), 255) for v in rgb)
    name = CORNER_NAMES.get((whole[0], whole[1], whole[2]))
    shown = hex_colour(rgb)
    return shown if name is None else f"{name} ({shown})"


def channel_levels(rgb: Floats, levels: Levels, basis: Basis) -> ColourGrid:
    """sRGB values (..., 3) on the 0..255 scale to each channel's nearest level, (3, ...)."""
    values = from_display(np.asarray(rgb, dtype=np.float64) / 255.0, basis)
    ranks = [nearest_levels(values[channel], levels[channel]) for channel in range(3)]
    return np.stack(ranks)


def colour_ranks(rgb: RGB, levels: Levels, basis: Basis) -> Ranks:
    """One colour's level in each channel."""
    found = channel_levels(np.array(rgb), levels, basis)
    return int(found[0]), int(found[1]), int(found[2])


def level_fractions(ranks: Grid, levels: int) -> Floats:
    """Level r of |A| as (r - 1) / (|A| - 1): how a target image shows a channel's level."""
    fractions: Floats = (np.asarray(ranks, dtype=np.float64) - 1) / (levels - 1)
    return fractions


def reachable_rgb(ranks: Ranks, levels: Levels, basis: Basis) -> RGB:
    """The displayed sRGB values (0..255) that stand for a colour of levels."""
    fractions = np.array([(r - 1) / (n - 1) for r, n in zip(ranks, levels, strict=True)])
    shown = np.floor(to_display(fractions, basis) * 255 + 0.5)
    return float(shown[0]), float(shown[1]), float(shown[2])


@dataclass(frozen=True)
class ColourLayer:
    """A colour target on the grid: each channel's ranks (3, rows, columns), and notes."""

    ranks: ColourGrid
    notes: tuple[str, ...] = ()


@dataclass(frozen=True)
class ColourContext:
    """What turns colours into levels: each channel's level count, the basis, the colours
    given for words and backgrounds, and the colour rule set's name (for notes)."""

    levels: Levels
    basis: Basis
    colours: TargetColours
    rules_name: str

    def ranks_of(self, rgb: RGB) -> Ranks:
        return colour_ranks(rgb, self.levels, self.basis)

    def option(self, what: str, default: RGB) -> RGB:
        text = self.colours.text if what == "--text-colour" else self.colours.background
        return default if text is None else css_colour(text, what)

    @property
    def reachable_count(self) -> int:
        return int(np.prod(self.levels))


def merge_notes(label: str, given: Sequence[tuple[str, RGB]], context: ColourContext) -> list[str]:
    """A note for every reachable colour that stands for one or more target colours it is not
    (the colours merged), naming them; nothing where every colour was reachable as given."""
    by_ranks: dict[Ranks, list[str]] = {}
    moved: set[Ranks] = set()
    for name, rgb in given:
        ranks = context.ranks_of(rgb)
        shown = reachable_rgb(ranks, context.levels, context.basis)
        if name not in by_ranks.setdefault(ranks, []):
            by_ranks[ranks].append(name)
        if hex_colour(shown) != hex_colour(rgb):
            moved.add(ranks)
    notes = []
    for ranks in sorted(moved):
        names = by_ranks[ranks]
        became = colour_name(reachable_rgb(ranks, context.levels, context.basis))
        listed = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]
        verb = "is" if len(names) == 1 else "are all"
        notes.append(
            f"{label}: {listed} {verb} shown as {became}, the nearest of the"
            f" {context.reachable_count} colours {context.rules_name} reaches (levels"
            f" {'/'.join(f'a{r}' for r in ranks)})"
        )
    return notes


def _filled(shape: tuple[int, int], ranks: Ranks) -> ColourGrid:
    return np.stack([np.full(shape, rank, dtype=np.int64) for rank in ranks])


def _where(mask: np.ndarray[Any, Any], inside: Ranks, outside: Ranks) -> ColourGrid:
    return np.stack(
        [np.where(mask, a, b).astype(np.int64) for a, b in zip(inside, outside, strict=True)]
    )


def _refuse_levels(spec: TargetSpec, fields: Sequence[str]) -> None:
    """A level given for a colour target would be ignored: refused, naming the colours."""
    given = [name for name in fields if getattr(spec, name, None) is not None]
    if given:
        message = (
            f"{spec.label}: {given[0]!r} (set by --text-level, --background-level, --thresholds"
            " or a preset's target key) picks grey levels; in colour give --text-colour and"
            " --background-colour (or text_colour and background_colour)"
        )
        raise ShapeError(message)


def _text_cells(spec: TextTarget, geometry: Geometry, context: ColourContext) -> ColourGridCells:
    """A word's cells in --text-colour (white), the rest at a1: a pattern's symbol."""
    _refuse_levels(spec, ("level", "background"))
    word = context.option("--text-colour", WHITE)
    shape = target_layer(replace(spec, level=2, background=1), geometry, 2)
    drawn = shape.ranks == 2
    named = ((f"the text colour {colour_name(word)}", word),)
    return ColourGridCells(_where(drawn, context.ranks_of(word), (1, 1, 1)), drawn, named)


def _text_layer(spec: TextTarget, geometry: Geometry, context: ColourContext) -> ColourLayer:
    _refuse_levels(spec, ("level", "background"))
    word = context.option("--text-colour", WHITE)
    background = context.option("--background-colour", BLACK)
    word_ranks, background_ranks = context.ranks_of(word), context.ranks_of(background)
    if word_ranks == background_ranks:
        shown = colour_name(reachable_rgb(word_ranks, context.levels, context.basis))
        message = (
            f"{spec.label}: the text colour {colour_name(word)} and the background colour"
            f" {colour_name(background)} both become {shown} with {context.rules_name};"
            " give colours further apart"
        )
        raise ShapeError(message)
    shape = target_layer(replace(spec, level=2, background=1), geometry, 2)
    ranks = _where(shape.ranks == 2, word_ranks, background_ranks)
    given = [
        (f"the text colour {colour_name(word)}", word),
        (f"the background colour {colour_name(background)}", background),
    ]
    return ColourLayer(ranks, (*shape.notes, *merge_notes(spec.label, given, context)))


def _svg_layer(spec: SvgTarget, geometry: Geometry, context: ColourContext) -> ColourLayer:
    cells, background = _svg_cells(spec, geometry, context)
    given = [("its background " + colour_name(background), background), *cells.colours]
    return ColourLayer(cells.ranks, tuple(merge_notes(spec.label, given, context)))


def _svg_cells(
    spec: SvgTarget, geometry: Geometry, context: ColourContext
) -> tuple[ColourGridCells, RGB]:
    """A drawing's cells, each in the colour that covers most of it, the rest in its
    background's colour; and that colour."""
    from afterimage_video.shapes.fit import no_cell_hint, place_drawing
    from afterimage_video.shapes.raster.paint import paint_cells
    from afterimage_video.shapes.raster.raster import union_bounds
    from afterimage_video.shapes.svg.drawing import read_svg

    _refuse_levels(spec, ("level", "background"))
    drawing = read_svg(spec.path)
    if not drawing.paints:
        message = f"{spec.label} draws nothing: no shape has a fill or stroke"
        raise FitError(message)
    if context.colours.background is not None or drawing.canvas_colour is None:
        background = context.option("--background-colour", BLACK)
    else:
        background = drawing.canvas_colour
    palette: list[Ranks] = [context.ranks_of(background)]
    paints = []
    for paint in drawing.paints:
        ranks = context.ranks_of(paint.colour)
        if ranks not in palette:
            palette.append(ranks)
        paints.append((paint.outline, palette.index(ranks) + 1))
    bounds = union_bounds(outline.bounds for outline, _ in paints)
    if bounds is None:
        message = f"{spec.label} draws nothing: its shapes have no outline"
        raise FitError(message)
    placement = place_drawing(bounds, geometry, spec.fit, spec.offset, spec.label)
    layer = paint_cells(paints, placement, geometry, len(palette), 1, spec.label)
    if not layer.drawn.any():
        message = f"{spec.label} covers no cell: {no_cell_hint(spec.fit)}"
        raise FitError(message)
    table = np.array(palette, dtype=np.int64)  # palette index - 1 -> each channel's rank
    grid = np.ascontiguousarray(np.moveaxis(table[layer.ranks - 1], -1, 0))
    given = tuple((colour_name(paint.colour), paint.colour) for paint in drawing.paints)
    return ColourGridCells(grid, layer.drawn, given), background


def _image_layer(spec: ImageTarget, geometry: Geometry, context: ColourContext) -> ColourLayer:
    from afterimage_video.shapes.bitmap.bitmap import picture_cells, read_picture

    _refuse_levels(spec, ("background", "thresholds"))
    picture = read_picture(spec.path)
    if picture.pixels.ndim == 2:  # 16-bit grey: every channel the same grey
        picture = replace(
            picture, pixels=np.repeat((picture.pixels >> 8).astype(np.uint8)[..., None], 4, axis=2)
        )
        picture.pixels[..., 3] = 255
    background = np.array(context.option("--background-colour", BLACK)) / 255.0
    means = []
    for channel in range(3):
        single = replace(picture, pixels=_one_channel(picture.pixels, channel))
        cells = picture_cells(single, geometry, spec.fit, spec.offset)
        mean = cells.ink + (1.0 - cells.opaque) * background[channel]
        means.append(np.where(cells.inside, mean, background[channel]))
    rgb = np.stack(means, axis=-1) * 255.0
    ranks = channel_levels(rgb, context.levels, context.basis)
    if all(np.all(ranks[c] == ranks[c].flat[0]) for c in range(3)):
        message = f"{spec.label}: every cell has one colour, so nothing would show"
        raise ShapeError(message)
    colours = np.unique(np.floor(rgb.reshape(-1, 3) + 0.5), axis=0)
    shown = np.unique(ranks.reshape(3, -1).T, axis=0)
    note = (
        f"{spec.label}: its cells' {len(colours):,} colours are shown as the {len(shown)} of the"
        f" {context.reachable_count} colours {context.rules_name} reaches nearest to them"
    )
    return ColourLayer(ranks, (note,) if len(colours) > len(shown) else ())


def _one_channel(pixels: np.ndarray[Any, Any], channel: int) -> np.ndarray[Any, Any]:
    """RGBA pixels whose grey is one channel's value, so that a picture's lightness reads it."""
    single = pixels.copy()
    for other in range(3):
        single[..., other] = pixels[..., channel]
    return single


@dataclass(frozen=True)
class ColourGridCells:
    """A grid file's ranks in every channel (3, rows, columns), where its shape is drawn,
    and the colours its rows use, each named for a note."""

    ranks: ColourGrid
    drawn: Mask
    colours: tuple[tuple[str, RGB], ...]


def _grid_cells(
    spec: GridTarget, geometry: Geometry, context: ColourContext, background: Ranks
) -> ColourGridCells:
    """The grid's cells: its levels in every channel, its colours each channel's nearest."""
    from afterimage_video.shapes.grids.asciigrid import (
        LegendColour,
        grid_layer,
        grid_with_legend,
        legend_levels,
    )

    grid, legend = grid_with_legend(spec.path, None if spec.legend is None else dict(spec.legend))
    name, common = str(spec.path), min(context.levels)

    def layer(levels: dict[str, int | str], level_count: int, channel: int) -> Any:
        return grid_layer(
            grid.lines,
            name,
            levels,
            geometry,
            level_count,
            background[channel],
            spec.offset,
            grid.first_line,
        )

    # First as levels alone (each colour at a1), so that a level is checked against every
    # channel's levels and any error is the one a grid of levels gives; then channel by channel.
    drawn = layer(legend_levels(legend, lambda _: 1), common, 0).drawn

    def level_in(channel: int) -> Callable[[LegendColour], int]:
        return lambda colour: context.ranks_of(colour.rgb)[channel]

    ranks = [
        layer(legend_levels(legend, level_in(c)), context.levels[c], c).ranks for c in range(3)
    ]
    used = set("".join(grid.lines))
    colours = tuple(
        (f"{character!r} = {colour_name(value.rgb)}", value.rgb)
        for character, value in sorted(legend.items())
        if isinstance(value, LegendColour) and character in used
    )
    return ColourGridCells(np.stack(ranks), drawn, colours)


def _grid_background(
    spec: GridTarget, context: ColourContext
) -> tuple[Ranks, list[tuple[str, RGB]]]:
    """A grid's background: its level in every channel, or --background-colour, or black."""
    if spec.background is None:
        colour = context.option("--background-colour", BLACK)
        return context.ranks_of(colour), [(f"the background colour {colour_name(colour)}", colour)]
    if context.colours.background is not None:
        message = (
            f"{spec.label}: both the background level {spec.background} (--background-level or"
            " 'background') and --background-colour set its background; give one"
        )
        raise ShapeError(message)
    level = checked_level(spec.background, 1, min(context.levels), f"{spec.label}: background")
    return (level, level, level), []


def _grid_layer(spec: GridTarget, geometry: Geometry, context: ColourContext) -> ColourLayer:
    background, named = _grid_background(spec, context)
    cells = _grid_cells(spec, geometry, context, background)
    if all(np.all(cells.ranks[c] == background[c]) for c in range(3)):
        shown = colour_name(reachable_rgb(background, context.levels, context.basis))
        message = (
            f"{spec.label}: every cell is {shown}, the background's colour, so nothing would"
            " show; give the legend other levels or colours, or another background"
        )
        raise ShapeError(message)
    notes = merge_notes(spec.label, [*named, *cells.colours], context)
    return ColourLayer(cells.ranks, tuple(notes))


def _pattern_layer(spec: PatternTarget, geometry: Geometry, context: ColourContext) -> ColourLayer:
    from afterimage_video.shapes.grids.patterns import pattern_ranks

    common = min(context.levels)
    if spec.colours is None:  # levels: the same in every channel
        plain = target_layer(replace(spec, symbol=None), geometry, common).ranks
        ranks, notes = np.stack([plain] * 3), []
    else:
        given = [
            (colour_name(rgb), rgb) for rgb in (css_colour(c, spec.label) for c in spec.colours)
        ]
        cycle = [context.ranks_of(rgb) for _, rgb in given]
        ranks = np.stack(
            [
                pattern_ranks(
                    spec.kind, geometry, spec.period, spec.direction, [r[c] for r in cycle]
                )
                for c in range(3)
            ]
        )
        notes = merge_notes(spec.label, given, context)
    if spec.symbol is None:
        return ColourLayer(ranks, tuple(notes))
    symbol = spec.symbol
    if isinstance(symbol, GridTarget | TextTarget | SvgTarget):  # in their colours
        if isinstance(symbol, GridTarget):
            cells = _grid_cells(symbol, geometry, context, (1, 1, 1))
        elif isinstance(symbol, TextTarget):
            cells = _text_cells(symbol, geometry, context)
        else:
            cells = _svg_cells(symbol, geometry, context)[0]
        drawn, symbol_ranks = cells.drawn, cells.ranks
        notes += merge_notes(symbol.label, cells.colours, context)
    else:  # a bitmap is drawn at its levels in every channel alike
        layer = target_layer(symbol, geometry, common)
        drawn, symbol_ranks = layer.drawn, np.stack([layer.ranks] * 3)
        notes += layer.notes
    return ColourLayer(np.where(drawn, symbol_ranks, ranks).astype(np.int64), tuple(notes))


def colour_layer(spec: TargetSpec, geometry: Geometry, context: ColourContext) -> ColourLayer:
    """A target's levels in every channel (see module doc)."""
    if isinstance(spec, TextTarget):
        return _text_layer(spec, geometry, context)
    if isinstance(spec, SvgTarget):
        return _svg_layer(spec, geometry, context)
    if isinstance(spec, ImageTarget):
        return _image_layer(spec, geometry, context)
    if isinstance(spec, GridTarget):
        return _grid_layer(spec, geometry, context)
    if isinstance(spec, PatternTarget):
        return _pattern_layer(spec, geometry, context)
    message = f"{spec.label}: not a target kind that can be drawn in colour"
    raise ShapeError(message)
