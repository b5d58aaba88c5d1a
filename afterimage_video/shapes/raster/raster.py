"""Outlines to cells: FreeType's coverage, composited in painting order.

Every outline (an SVG fill or stroke) is rasterised by FreeType at
``SUPERSAMPLING`` pixels a cell, as text is, with its own fill rule: the
points are converted as fontTools' FreeTypePen converts them, by numpy.
Outlines are painted in order, each covering what lies below it (coverage c
lets 1 - c of the lower paint show). A cell then takes the level that covers
most of its area, the canvas counting as the background level; on a tie the
level painted last wins, so a cell half covered by a shape is in the shape, as
for text. A cell is `drawn` when the outlines cover at least half of it
together.

The paints are laid from the top one down (:mod:`afterimage_video.shapes.raster.paint`);
a cell that a paint covers entirely takes what is left of it at once and is never
looked at again, and only cells that a paint covers in part are composited pixel by
pixel on the :class:`Canvas` here, so the cost follows the shapes' edges more than
their areas.
"""

from __future__ import annotations

import ctypes
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any

import freetype
import numpy as np
from fontTools.misc.transform import Transform
from fontTools.pens.boundsPen import BoundsPen
from fontTools.pens.freetypePen import FreeTypePen
from fontTools.pens.recordingPen import replayRecording
from freetype.ft_enums import (
    FT_CURVE_TAG_CONIC,
    FT_CURVE_TAG_CUBIC,
    FT_CURVE_TAG_ON,
    FT_OUTLINE_EVEN_ODD_FILL,
    FT_OUTLINE_NONE,
    FT_PIXEL_MODE_GRAY,
)
from freetype.ft_errors import FT_Exception
from freetype.ft_structs import FT_Bitmap, FT_Outline, FT_Vector
from freetype.ft_types import FT_Pos
from freetype.raw import FT_Outline_Get_Bitmap

from afterimage_video.arrays import Floats, Grey, Grid, Mask
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import SUPERSAMPLING, Placement

Point = tuple[float, float]
PenOp = tuple[str, tuple[Point, ...]]
Bounds = tuple[float, float, float, float]

_STRAIGHT = frozenset({"moveTo", "lineTo", "closePath", "endPath"})

# FT_Outline counts points and contours in C shorts.
MAX_OUTLINE_POINTS = 32_000
MAX_OUTLINE_CONTOURS = 32_000


@dataclass(frozen=True)
class Outline:
    """Contours in drawing units (y down), recorded as fontTools pen operations.

    `union` marks an outline made of convex pieces of one orientation (a
    stroke): its contours may be rasterised in batches and combined, since
    their union is what is filled.
    """

    ops: tuple[PenOp, ...]
    source: str
    even_odd: bool = False
    union: bool = False

    @cached_property
    def bounds(self) -> Bounds | None:
        """The tight box of the contours, computed once."""
        return outline_bounds(self.ops)

    @cached_property
    def edges(self) -> Floats:
        """(edges, 2 ends, x and y): the straight edges of the contours, curves by their
        control polygons, closing edges included."""
        found: list[tuple[Point, Point]] = []
        start = last = None
        for op, points in self.ops:
            if op == "moveTo":
                if start is not None and last is not None and last != start:
                    found.append((last, start))
                start = last = points[0]
                continue
            for point in points:
                if last is not None:
                    found.append((last, point))
                last = point
        if start is not None and last is not None and last != start:
            found.append((last, start))
        return np.asarray(found, dtype=np.float64).reshape(-1, 2, 2)


def record(draw: Iterable[PenOp], transform: Transform | None = None) -> tuple[PenOp, ...]:
    """Pen operations, optionally through an affine transform, as a plain tuple.

    The points are transformed as fontTools' TransformPen transforms them, by the
    same arithmetic, without a pen call for each operation.
    """
    xx, xy, yx, yy, dx, dy = transform if transform is not None else (1, 0, 0, 1, 0, 0)
    if (xx, xy, yx, yy, dx, dy) == (1, 0, 0, 1, 0, 0):
        return tuple([(op, tuple(args)) for op, args in draw])
    return tuple(
        [
            (op, tuple([(xx * x + yx * y + dx, xy * x + yy * y + dy) for x, y in args]))
            for op, args in draw
        ]
    )


def outline_bounds(ops: Sequence[PenOp]) -> Bounds | None:
    """The tight box of the contours (curves by their extremes), None for no contour."""
    if all(op in _STRAIGHT for op, _ in ops):
        # Without curves the box is that of the points, as BoundsPen finds it.
        xs = [x for _, points in ops for x, _ in points]
        ys = [y for _, points in ops for _, y in points]
        return (min(xs), min(ys), max(xs), max(ys)) if xs else None
    pen = BoundsPen(None)
    replayRecording(list(ops), pen)
    if pen.bounds is None:
        return None
    xmin, ymin, xmax, ymax = pen.bounds
    return float(xmin), float(ymin), float(xmax), float(ymax)


def union_bounds(boxes: Iterable[Bounds | None]) -> Bounds | None:
    present = [box for box in boxes if box is not None]
    if not present:
        return None
    return (
        min(box[0] for box in present),
        min(box[1] for box in present),
        max(box[2] for box in present),
        max(box[3] for box in present),
    )


def point_count(ops: Sequence[PenOp]) -> int:
    return sum(len(args) for _, args in ops)


def _contours(ops: Sequence[PenOp]) -> list[list[PenOp]]:
    contours: list[list[PenOp]] = []
    for op in ops:
        if op[0] == "moveTo" or not contours:
            contours.append([])
        contours[-1].append(op)
    return contours


def _batches(outline: Outline) -> Sequence[Sequence[PenOp]]:
    """The outline in pieces FreeType can take; only a union may be cut up."""
    starts = sum(1 for op, _ in outline.ops if op == "moveTo")
    if point_count(outline.ops) <= MAX_OUTLINE_POINTS and starts <= MAX_OUTLINE_CONTOURS:
        return [outline.ops]
    contours = _contours(outline.ops)
    if not outline.union:
        message = (
            f"{outline.source} has more than {MAX_OUTLINE_POINTS} points or"
            f" {MAX_OUTLINE_CONTOURS} contours; simplify the path"
        )
        raise ShapeError(message)
    batches: list[list[PenOp]] = [[]]
    points = 0
    for contour in contours:
        size = point_count(contour)
        if batches[-1] and (points + size > MAX_OUTLINE_POINTS or len(batches[-1]) > 4000):
            batches.append([])
            points = 0
        batches[-1].extend(contour)
        points += size
    return batches


@dataclass(frozen=True)
class Window:
    """A block of whole cells, rows r0..r1 and columns c0..c1 (ends excluded)."""

    r0: int
    r1: int
    c0: int
    c1: int


def cell_window(box: Bounds, placement: Placement, geometry: Geometry) -> Window | None:
    """The cells an outline's box touches, clipped to the grid; None if it touches none."""
    xmin, ymin, xmax, ymax = box
    s = placement.scale
    c0 = math.floor((xmin - placement.x0) * s + placement.left)
    c1 = math.ceil((xmax - placement.x0) * s + placement.left)
    r0 = math.floor((ymin - placement.y0) * s + placement.top)
    r1 = math.ceil((ymax - placement.y0) * s + placement.top)
    c0, r0 = max(c0, 0), max(r0, 0)
    c1, r1 = min(c1, geometry.columns), min(r1, geometry.rows)
    if c0 >= c1 or r0 >= r1:
        return None
    return Window(r0, r1, c0, c1)


_TAGS = {
    "lineTo": (FT_CURVE_TAG_ON,),
    "curveTo": (FT_CURVE_TAG_CUBIC, FT_CURVE_TAG_CUBIC, FT_CURVE_TAG_ON),
    "qCurveTo": (FT_CURVE_TAG_CONIC, FT_CURVE_TAG_ON),
}
_POSITIONS = np.dtype(f"i{ctypes.sizeof(FT_Pos)}")


_ARITY = {"moveTo": 1, "lineTo": 1, "curveTo": 3, "qCurveTo": 2, "closePath": 0, "endPath": 0}
_OP_TAGS = {"moveTo": (FT_CURVE_TAG_ON,), "closePath": (), "endPath": (), **_TAGS}


def _ft_points(ops: Sequence[PenOp]) -> tuple[list[Point], list[int], list[int]] | None:
    """The points, tags and contour ends FreeTypePen would make of the ops, or None for ops
    it would take apart first (curves of other than one segment)."""
    if not ops or ops[0][0] != "moveTo" or any(_ARITY.get(op) != len(a) for op, a in ops):
        return None
    points = [point for _, args in ops for point in args]
    tags = [tag for op, _ in ops for tag in _OP_TAGS[op]]
    ends = []
    position = 0
    for op, args in ops:
        if op == "moveTo" and position:
            ends.append(position - 1)
        position += len(args)
    ends.append(position - 1)
    return points, tags, ends


def _pen_render(
    ops: Sequence[PenOp], width: int, height: int, transform: Transform, even_odd: bool
) -> Grey:
    """FreeTypePen's own rendering, for the ops :func:`_ft_points` cannot turn into points."""
    pen = FreeTypePen(None)
    replayRecording(list(ops), pen)
    buffer, _ = pen.buffer(width=width, height=height, transform=transform, evenOdd=even_odd)
    return np.frombuffer(buffer, dtype=np.uint8).reshape(height, width)


def _ft_positions(points: Sequence[Point], transform: Transform) -> np.ndarray[Any, Any]:
    """The points transformed and in FreeType's 26.6 fixed point, rounded as FreeTypePen does."""
    xy = np.asarray(points, dtype=np.float64)
    xx, xy_, yx, yy, dx, dy = transform
    moved = np.empty_like(xy)
    moved[:, 0] = xx * xy[:, 0] + yx * xy[:, 1] + dx
    moved[:, 1] = xy_ * xy[:, 0] + yy * xy[:, 1] + dy
    return np.ascontiguousarray(np.floor(moved * 64 + 0.5), dtype=_POSITIONS)


def _ft_render(
    ops: Sequence[PenOp], width: int, height: int, transform: Transform, even_odd: bool
) -> Grey:
    """What FreeTypePen(...).buffer(width, height, transform, evenOdd) renders, built with
    numpy: FreeTypePen converts and rounds every point in Python, which for a drawing of
    thousands of small shapes is most of its cost. Its own rounding (points x 64, halves
    up) and FreeType's rasteriser are the same, so the pixels are."""
    found = _ft_points(ops)
    if found is None:
        return _pen_render(ops, width, height, transform, even_odd)
    points, tags, ends = found
    bitmap_buffer = ctypes.create_string_buffer(width * height)
    if points:
        positions = _ft_positions(points, transform)
        outline = FT_Outline(
            ctypes.c_short(len(ends)),
            ctypes.c_short(len(points)),
            (FT_Vector * len(points)).from_buffer(positions),
            (ctypes.c_ubyte * len(tags))(*tags),
            (ctypes.c_short * len(ends))(*ends),
            ctypes.c_int(FT_OUTLINE_EVEN_ODD_FILL if even_odd else FT_OUTLINE_NONE),
        )
        bitmap = FT_Bitmap(
            ctypes.c_int(height),
            ctypes.c_int(width),
            ctypes.c_int(width),
            ctypes.cast(bitmap_buffer, ctypes.POINTER(ctypes.c_ubyte)),
            ctypes.c_short(256),
            ctypes.c_ubyte(FT_PIXEL_MODE_GRAY),
            ctypes.c_char(0),
            ctypes.c_void_p(None),
        )
        error = FT_Outline_Get_Bitmap(
            freetype.get_handle(), ctypes.byref(outline), ctypes.byref(bitmap)
        )
        if error:
            raise FT_Exception(error)
    pixels = np.frombuffer(memoryview(bitmap_buffer).cast("B"), dtype=np.uint8)
    return pixels.reshape(height, width)


def _window_transform(placement: Placement, window: Window) -> Transform:
    """Drawing units to the window's fine pixels, FreeType's y axis pointing up from the
    bitmap's bottom edge (the drawing's points down)."""
    fine = placement.scale * SUPERSAMPLING
    height = (window.r1 - window.r0) * SUPERSAMPLING
    return Transform(
        fine,
        0,
        0,
        -fine,
        (placement.left - window.c0) * SUPERSAMPLING - fine * placement.x0,
        height - (placement.top - window.r0) * SUPERSAMPLING + fine * placement.y0,
    )


def _halves(window: Window) -> tuple[Window, Window, int] | None:
    """The window cut in two across its longer side (axis 0: rows), None for one cell."""
    rows, columns = window.r1 - window.r0, window.c1 - window.c0
    if rows >= columns and rows > 1:
        middle = window.r0 + rows // 2
        return Window(window.r0, middle, window.c0, window.c1), replace(window, r0=middle), 0
    if columns > 1:
        middle = window.c0 + columns // 2
        return Window(window.r0, window.r1, window.c0, middle), replace(window, c0=middle), 1
    return None


def _render_window(
    ops: Sequence[PenOp], placement: Placement, window: Window, outline: Outline
) -> Grey:
    """One batch of contours over the window. FreeType 2.13 reports a "raster overflow"
    for some long, nearly diagonal edges across a bitmap of a thousand pixels or more;
    the window is then rendered in halves, which it draws."""
    width = (window.c1 - window.c0) * SUPERSAMPLING
    height = (window.r1 - window.r0) * SUPERSAMPLING
    transform = _window_transform(placement, window)
    try:
        return _ft_render(ops, width, height, transform, outline.even_odd)
    except FT_Exception as error:
        halves = _halves(window)
        if halves is None:
            message = f"{outline.source}: FreeType cannot rasterise it ({error})"
            raise ShapeError(message) from None
    first, second, axis = halves
    parts = (_render_window(ops, placement, part, outline) for part in (first, second))
    return np.concatenate(tuple(parts), axis=axis)


def render_bytes(outline: Outline, placement: Placement, window: Window) -> Grey:
    """FreeType's coverage of the window's fine pixels, 0..255, SUPERSAMPLING a cell, top first."""
    coverage: Grey | None = None
    for batch in _batches(outline):
        part = _render_window(batch, placement, window, outline)
        coverage = part if coverage is None else np.maximum(coverage, part)
    assert coverage is not None  # _batches gives at least one batch
    return coverage


def render_outline(outline: Outline, placement: Placement, window: Window) -> Floats:
    """Coverage in [0, 1] of the window's fine pixels, SUPERSAMPLING a cell, top row first."""
    return np.asarray(render_bytes(outline, placement, window) / 255.0, dtype=np.float64)


def _cell_blocks(fine: Grey, rows: int, columns: int) -> Grey:
    """(rows, S, columns, S): the fine pixels of each cell, as a view."""
    return fine.reshape(rows, SUPERSAMPLING, columns, SUPERSAMPLING)


def classify_cells(fine: Grey, rows: int, columns: int) -> tuple[Mask, Mask]:
    """(full, empty): the cells every fine pixel of which is covered, and none of which is.

    With 8 fine pixels a cell, each cell's row of them is read as one 64-bit word, so
    the test costs an eighth of a pass over the pixels.
    """
    if SUPERSAMPLING == 8:
        words = np.ascontiguousarray(fine).view(np.uint64).reshape(rows, SUPERSAMPLING, columns)
        full = np.all(words == np.uint64(0xFFFF_FFFF_FFFF_FFFF), axis=1)
        empty = np.all(words == 0, axis=1)
        return full, empty
    blocks = _cell_blocks(fine, rows, columns)
    return blocks.min(axis=(1, 3)) == 255, blocks.max(axis=(1, 3)) == 0


def _partial_blocks(fine: Grey, rows: int, columns: int, rr: Grid, cc: Grid) -> Grey:
    """(k, S, S): the fine pixels of the cells (rr, cc), gathered as 64-bit words when a
    cell's row of pixels is one (S = 8), which moves an eighth as many elements."""
    if SUPERSAMPLING == 8:
        words = np.ascontiguousarray(fine).view(np.uint64).reshape(rows, SUPERSAMPLING, columns)
        gathered = np.ascontiguousarray(words[rr, :, cc])
        return gathered.view(np.uint8).reshape(len(rr), SUPERSAMPLING, SUPERSAMPLING)
    return _cell_blocks(fine, rows, columns)[rr, :, cc, :]


@dataclass
class Canvas:
    """What the paints above have left uncovered, kept per cell where a cell is simple.

    `uncovered` holds each cell's fine pixels (cell-major: rows, columns, S, S),
    `remaining` their mean; `cleared` marks the cells some paint covered
    entirely, whose pixels are all 0 from then on and are never looked at again.
    """

    uncovered: Floats
    remaining: Floats
    cleared: Mask

    @classmethod
    def blank(cls, rows: int, columns: int) -> Canvas:
        return cls(
            uncovered=np.ones((rows, columns, SUPERSAMPLING, SUPERSAMPLING), dtype=np.float64),
            remaining=np.ones((rows, columns), dtype=np.float64),
            cleared=np.zeros((rows, columns), dtype=np.bool_),
        )

    def paint(self, fine: Grey, window: Window) -> Floats:
        """Lay a paint's coverage over the window; its visible area per cell (0..1)."""
        rows, columns = window.r1 - window.r0, window.c1 - window.c0
        cells = np.s_[window.r0 : window.r1, window.c0 : window.c1]
        full, empty = classify_cells(fine, rows, columns)
        cleared, remaining = self.cleared[cells], self.remaining[cells]  # views
        # A cell the paint covers entirely shows all that is left of it, and is then done.
        whole = full & ~cleared
        visible = np.where(whole, remaining, 0.0)
        remaining[whole] = 0.0
        cleared |= whole
        # A cell it covers in part: pixel by pixel, as the module doc says.
        rr, cc = np.nonzero(~(full | empty | cleared))
        if rr.size:
            coverage = _partial_blocks(fine, rows, columns, rr, cc) / 255.0
            r, c = rr + window.r0, cc + window.c0
            below = self.uncovered[r, c]
            visible[rr, cc] = (coverage * below).sum(axis=(1, 2)) / SUPERSAMPLING**2
            below *= 1.0 - coverage
            self.uncovered[r, c] = below
            self.remaining[r, c] = below.sum(axis=(1, 2)) / SUPERSAMPLING**2
        return visible

    def open_part(self, window: Window) -> Window | None:
        """The window cut to the cells it has that are not yet covered; None if it has none."""
        open_cells = ~self.cleared[window.r0 : window.r1, window.c0 : window.c1]
        rows, columns = np.nonzero(open_cells.any(axis=1))[0], np.nonzero(open_cells.any(axis=0))[0]
        if rows.size == 0:
            return None
        return Window(
            window.r0 + int(rows[0]),
            window.r0 + int(rows[-1]) + 1,
            window.c0 + int(columns[0]),
            window.c0 + int(columns[-1]) + 1,
        )
