"""SVG drawings to outlines, each with the lightness of its fill or stroke; parsed safely.

This module walks the element tree and collects the paints; the reader's other
parts stand in modules of their own:

- :mod:`xml`: XML through expat with a DOCTYPE's internal subset refused (no
  entity can be declared, hence none expanded: no "billion laughs", no external
  entity), parameter entities and external DTDs never read, nothing fetched;
  at most ``MAX_ELEMENTS`` elements nested ``MAX_DEPTH`` deep; and here at
  most ``MAX_BYTES`` bytes and ``MAX_POINTS`` outline points, so a hostile file
  ends in an error, not a hang;
- :mod:`values`: numbers, lengths, transform lists (matrix, translate, scale,
  rotate, skewX, skewY), colours and opacities;
- :mod:`style`: presentation attributes and ``style`` declarations with
  inheritance: fill, fill-rule, stroke, stroke-width, stroke-linecap,
  stroke-linejoin, stroke-miterlimit, color/currentColor, display, visibility,
  paint-order and opacities of 0 or 1;
- :mod:`geometry`: the elements path (fontTools' svgLib parses its data: every
  command, arcs as cubic curves), rect (rounded too), circle, ellipse, line,
  polyline and polygon;
- :mod:`stroke`: strokes outlined (svgLib draws every path as a fill).

Here: shapes inside g and a, transforms composed down the tree, each shape's
fill and stroke in painting order. svgLib's own ``SVGPath`` reads neither
styles nor group transforms nor fill rules, and leaves entity expansion to the
XML library, hence all of the above.

A fill or stroke's lightness (see :mod:`lightness`) later picks its level. An
element with fill="none" and no stroke draws nothing; a line never fills. What
would change the picture and cannot be drawn as flat levels is an error naming
the element: gradients, partial opacity, clip paths, masks, filters, markers,
text, images, ``use`` and CSS style sheets.

The first shape, if it is a rectangle covering the whole viewBox (the usual
background of an exported drawing), is the canvas: its lightness gives the
background level of the whole grid, and it does not count towards the
drawing's size.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from fontTools.misc.transform import Transform

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.lightness import rgb_lightness
from afterimage_video.shapes.raster.raster import (
    MAX_OUTLINE_POINTS,
    Outline,
    PenOp,
    outline_bounds,
    point_count,
    record,
)
from afterimage_video.shapes.svg.geometry import GEOMETRY
from afterimage_video.shapes.svg.stroke import StrokeStyle, stroke_outline
from afterimage_video.shapes.svg.style import Style, cascade, check_refused, declarations, hidden
from afterimage_video.shapes.svg.values import (
    Viewport,
    attribute,
    flat_colour,
    numbers,
    parse_transform,
)
from afterimage_video.shapes.svg.xml import Node, parse_xml
from afterimage_video.sourcefile import read_limited

MAX_BYTES = 4 * 1024 * 1024
MAX_POINTS = 100_000
# Transform functions (translate(), rotate(), ...) in all the drawing's transform lists: an
# editor writes one an element, while 4 MiB of them would take seconds to compose.
MAX_TRANSFORMS = 10_000
# Coordinates, in user units and after transforms, lie within +-MAX_COORDINATE: two such
# numbers never overflow when subtracted or summed, so a drawing's size is always finite.
MAX_COORDINATE = 1e15

CONTAINERS = frozenset({"g", "a"})
SHAPES = frozenset({"path", "rect", "circle", "ellipse", "line", "polyline", "polygon"})
# Never drawn where they stand: definitions, metadata, animation (a still is drawn).
NOT_DRAWN = frozenset(
    {
        "defs",
        "title",
        "desc",
        "metadata",
        "symbol",
        "clipPath",
        "mask",
        "linearGradient",
        "radialGradient",
        "pattern",
        "marker",
        "filter",
        "script",
        "style",
        "animate",
        "animateMotion",
        "animateTransform",
        "set",
        "view",
        "cursor",
    }
)
# What to do with an element that is not drawn here, in words an editor's menus use.
UNSUPPORTED_ADVICE = {
    "svg": (
        "remove the inner <svg> wrapper, or replace it with a <g> (a transform="
        '"translate(x, y)" for its x and y, and its viewBox scale if it has one)'
    ),
    "text": "convert the text to paths (Inkscape: Path > Object to Path)",
    "tspan": "convert the text to paths (Inkscape: Path > Object to Path)",
    "textPath": "convert the text to paths (Inkscape: Path > Object to Path)",
    "use": ("replace it with a copy of what it refers to (Inkscape: Edit > Clone > Unlink Clone)"),
    "image": "remove it (a bitmap is a target of its own: --image FILE)",
    "foreignObject": "remove it",
    "switch": "remove the <switch> wrapper, keeping the one child to draw",
}


@dataclass(frozen=True)
class SvgPaint:
    """One painted outline in the drawing's coordinates (y down) and its lightness in [0, 1]."""

    outline: Outline
    lightness: float
    colour: tuple[float, float, float] = (0.0, 0.0, 0.0)  # sRGB 0..255, for colour renders


@dataclass(frozen=True)
class SvgDrawing:
    """The paints in painting order; `canvas` is the lightness of a background rectangle."""

    name: str
    paints: tuple[SvgPaint, ...]
    canvas: float | None = None
    canvas_colour: tuple[float, float, float] | None = None  # the background rectangle's


# ---------------------------------------------------------------- the tree walk


@dataclass
class _Drawing:
    """What the walk collects: paints in order, their point count, the canvas if any."""

    name: str
    viewport: Viewport | None
    paints: list[SvgPaint] = field(default_factory=list)
    points: int = 0
    canvas: float | None = None
    canvas_colour: tuple[float, float, float] | None = None
    transforms: int = 0
    stroke_points: int = 0  # of `points`, those of stroke outlines
    strokes: int = 0

    def transform(self, text: str, where: str) -> Transform:
        """A transform list, counted against MAX_TRANSFORMS before it is parsed."""
        self.transforms += text.count("(")
        if self.transforms > MAX_TRANSFORMS:
            message = (
                f"{where}: more than {MAX_TRANSFORMS:,} transform functions in the drawing;"
                " simplify it"
            )
            raise ShapeError(message)
        return parse_transform(text, where)

    def add(self, outline: Outline, colour: tuple[float, float, float]) -> None:
        points = point_count(outline.ops)
        if points > MAX_OUTLINE_POINTS and not outline.union:
            message = f"{outline.source}: more than {MAX_OUTLINE_POINTS:,} points; simplify it"
            raise ShapeError(message)
        self.points += points
        if outline.source.endswith(" stroke"):
            self.stroke_points += points
            self.strokes += 1
        if self.points > MAX_POINTS:
            raise ShapeError(self.too_many_points(self.name))
        self.paints.append(SvgPaint(outline, rgb_lightness(*colour), colour))

    def too_many_points(self, where: str, stroke: str = "") -> str:
        """The outline point limit's error, with where the points came from: a stroke is
        outlined as a band around its path, several times the path's points, so many thin
        strokes (hairlines, as flag drawings have) can exceed it on their own."""
        message = f"{where}: the drawing needs more than {MAX_POINTS:,} outline points{stroke}"
        if self.strokes == 0:
            return message + "; simplify the drawing"
        return (
            f"{message} ({self.points:,} so far, {self.stroke_points:,} of them from"
            f" {self.strokes:,} outlined strokes); remove thin strokes (a stroke narrower than"
            ' a cell does not show on the grid: stroke="none") or simplify the drawing'
        )

    def covers_viewport(self, ops: tuple[PenOp, ...]) -> bool:
        box = outline_bounds(ops)
        if self.viewport is None or box is None:
            return False
        vx0, vy0, vx1, vy1 = self.viewport
        slack = 1e-6 * max(vx1 - vx0, vy1 - vy0)
        return (
            box[0] <= vx0 + slack
            and box[1] <= vy0 + slack
            and box[2] >= vx1 - slack
            and box[3] >= vy1 - slack
        )


def _viewport(root: Node, name: str) -> Viewport | None:
    """The user-space rectangle the drawing shows: its viewBox, else 0,0 to width,height."""
    where = f"{name} line {root.line}: <svg>"
    if "viewBox" in root.attrs:
        values = numbers(root.attrs["viewBox"], where, "viewBox")
        if len(values) != 4 or values[2] <= 0 or values[3] <= 0:
            message = f"{where}: viewBox {root.attrs['viewBox']!r} must be 'x y width height'"
            raise ShapeError(f"{message} with a positive width and height")
        x, y, width, height = values
        return x, y, x + width, y + height
    try:
        size = (attribute(root, "width", where, None), attribute(root, "height", where, None))
    except ShapeError:
        return None  # e.g. width="100%": no fixed viewport, so no background rectangle
    if not size[0] or not size[1]:
        return None
    return 0.0, 0.0, size[0], size[1]


def _check_coordinates(ops: Sequence[PenOp], where: str, after: str) -> None:
    """Every coordinate within +-MAX_COORDINATE (a NaN or an infinity is not)."""
    values = [value for _, points in ops for point in points for value in point]
    # A finite sum means no NaN and no infinity, so that min and max can be trusted.
    if values and not (
        math.isfinite(sum(values))
        and -MAX_COORDINATE <= min(values) <= max(values) <= MAX_COORDINATE
    ):
        limit = f"{MAX_COORDINATE:.0e}".replace("e+", "e")
        message = (
            f"{where}: a coordinate beyond +-{limit} user units{after}; scale the drawing down"
        )
        raise ShapeError(message)


def _shape(node: Node, style: Style, ctm: Transform, where: str, drawing: _Drawing) -> None:
    """A shape's fill, then its stroke (SVG's painting order, or the other way round as its
    paint-order says), in the drawing's coordinates."""
    if not style.visible:
        return
    ops = GEOMETRY[node.tag](node, where, drawing.viewport)
    if not ops:
        return
    _check_coordinates(ops, where, "")
    if style.stroke_first:
        _stroke(ops, style, ctm, where, drawing)
    fill = None
    if node.tag != "line" and style.fill_opacity > 0:
        fill = flat_colour(style.fill, where, "fill")
    if fill is not None:
        outline = Outline(record(ops, ctm), where, even_odd=style.even_odd)
        _check_coordinates(outline.ops, where, " after transforms")
        first = not drawing.paints and drawing.canvas is None
        if first and node.tag == "rect" and drawing.covers_viewport(outline.ops):
            drawing.canvas, drawing.canvas_colour = rgb_lightness(*fill), fill
        else:
            drawing.add(outline, fill)
    if not style.stroke_first:
        _stroke(ops, style, ctm, where, drawing)


def _stroke(ops: list[PenOp], style: Style, ctm: Transform, where: str, drawing: _Drawing) -> None:
    """A shape's stroke, outlined in its own coordinates and then transformed."""
    stroke = None
    if style.stroke_width > 0 and style.stroke_opacity > 0:
        stroke = flat_colour(style.stroke, where, "stroke")
    if stroke is not None:
        stroke_style = StrokeStyle(
            style.stroke_width, style.stroke_linecap, style.stroke_linejoin, style.stroke_miterlimit
        )
        budget = MAX_POINTS - drawing.points
        outline_ops = stroke_outline(ops, stroke_style, budget)
        if outline_ops is None:
            drawing.strokes += 1
            raise ShapeError(drawing.too_many_points(where, " with this stroke"))
        stroked = Outline(record(outline_ops, ctm), f"{where} stroke", union=True)
        _check_coordinates(stroked.ops, f"{where} stroke", " with its width and transforms")
        drawing.add(stroked, stroke)


def _walk(node: Node, style: Style, ctm: Transform, drawing: _Drawing) -> None:
    for child in node.children:
        if not child.svg:
            continue  # an editor's own elements (Inkscape, Illustrator): not part of the picture
        where = f"{drawing.name} line {child.line}: <{child.tag}>"
        if child.tag in NOT_DRAWN:
            if child.tag == "style" and "".join(child.text).strip():
                message = (
                    f"{where}: CSS style sheets are not supported; use presentation attributes"
                    ' (fill=...) or style="..." on the elements'
                )
                raise ShapeError(message)
            continue
        if child.tag not in CONTAINERS and child.tag not in SHAPES:
            supported = ", ".join(sorted(CONTAINERS | SHAPES))
            advice = UNSUPPORTED_ADVICE.get(child.tag, "remove it or convert it to paths")
            message = f"{where} is not supported: {advice}; supported: {supported}"
            raise ShapeError(message)
        declared = declarations(child, where)
        if hidden(declared, where):
            continue
        check_refused(declared, where)
        child_style = cascade(style, declared, where)
        child_ctm = ctm
        if "transform" in child.attrs:
            child_ctm = ctm.transform(drawing.transform(child.attrs["transform"], where))
        if child.tag in CONTAINERS:
            _walk(child, child_style, child_ctm, drawing)
        else:
            _shape(child, child_style, child_ctm, where, drawing)


def parse_svg(data: bytes, name: str) -> SvgDrawing:
    """An SVG document's paints; `name` (the file) is named in every error."""
    if data[:2] == b"\x1f\x8b":
        message = f"{name}: a compressed SVG (.svgz) is not supported; decompress it first"
        raise ShapeError(message)
    root = parse_xml(data, name)
    where = f"{name} line {root.line}: <svg>"
    drawing = _Drawing(name, _viewport(root, name))
    declared = declarations(root, where)
    if hidden(declared, where):
        return SvgDrawing(name, ())
    check_refused(declared, where)
    style = cascade(Style(), declared, where)
    ctm = Transform()
    if "transform" in root.attrs:
        ctm = drawing.transform(root.attrs["transform"], where)
    _walk(root, style, ctm, drawing)
    return SvgDrawing(name, tuple(drawing.paints), drawing.canvas, drawing.canvas_colour)


def read_svg(path: Path) -> SvgDrawing:
    """An SVG file's paints; a file over MAX_BYTES is refused before it is read."""
    return parse_svg(read_limited(path, MAX_BYTES, "SVG"), str(path))
