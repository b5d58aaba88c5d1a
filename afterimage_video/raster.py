"""Outlines to cells: fontTools' FreeTypePen coverage, composited in painting order.

Every outline (an SVG fill or stroke) is drawn onto a ``FreeTypePen`` at
``SUPERSAMPLING`` pixels a cell, the same path text takes, with its own fill
rule. Outlines are painted in order, each covering what lies below it
(coverage c lets 1 - c of the lower paint show). A cell then takes the level
that covers most of its area, the canvas counting as the background level; on
a tie the level painted last wins, so a cell half covered by a shape is in the
shape, as for text. A cell is `drawn` when the outlines cover at least half of
it together.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from fontTools.misc.transform import Transform
from fontTools.pens.boundsPen import BoundsPen
from fontTools.pens.freetypePen import FreeTypePen
from fontTools.pens.recordingPen import RecordingPen, replayRecording
from fontTools.pens.transformPen import TransformPen

from .errors import ShapeError
from .fit import Placement
from .grid import Geometry
from .layer import Floats, Layer
from .text import SUPERSAMPLING

Point = tuple[float, float]
PenOp = tuple[str, tuple[Point, ...]]
Bounds = tuple[float, float, float, float]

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


def record(draw: Iterable[PenOp], transform: Transform | None = None) -> tuple[PenOp, ...]:
    """Pen operations, optionally through an affine transform, as a plain tuple."""
    pen = RecordingPen()
    target = pen if transform is None else TransformPen(pen, transform)
    replayRecording(list(draw), target)
    return tuple((op, tuple((float(x), float(y)) for x, y in args)) for op, args in pen.value)


def outline_bounds(ops: Sequence[PenOp]) -> Bounds | None:
    """The tight box of the contours (curves by their extremes), None for no contour."""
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


def _batches(outline: Outline) -> list[list[PenOp]]:
    """The outline in pieces FreeType can take; only a union may be cut up."""
    contours = _contours(outline.ops)
    if point_count(outline.ops) <= MAX_OUTLINE_POINTS and len(contours) <= MAX_OUTLINE_CONTOURS:
        return [list(outline.ops)]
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


def render_outline(outline: Outline, placement: Placement, window: Window) -> Floats:
    """Coverage in [0, 1] of the window's fine pixels, SUPERSAMPLING a cell, top row first."""
    fine = placement.scale * SUPERSAMPLING
    width = (window.c1 - window.c0) * SUPERSAMPLING
    height = (window.r1 - window.r0) * SUPERSAMPLING
    # FreeType's y axis points up from the bitmap's bottom edge; the drawing's points down.
    transform = Transform(
        fine,
        0,
        0,
        -fine,
        (placement.left - window.c0) * SUPERSAMPLING - fine * placement.x0,
        height - (placement.top - window.r0) * SUPERSAMPLING + fine * placement.y0,
    )
    coverage = np.zeros((height, width), dtype=np.float64)
    for batch in _batches(outline):
        pen = FreeTypePen(None)
        replayRecording(batch, pen)
        part = pen.array(width=width, height=height, transform=transform, evenOdd=outline.even_odd)
        coverage = np.maximum(coverage, np.asarray(part, dtype=np.float64))
    return coverage


def _cell_sums(fine: Floats) -> Floats:
    rows, columns = fine.shape[0] // SUPERSAMPLING, fine.shape[1] // SUPERSAMPLING
    blocks = fine.reshape(rows, SUPERSAMPLING, columns, SUPERSAMPLING)
    return np.asarray(blocks.sum(axis=(1, 3)) / SUPERSAMPLING**2, dtype=np.float64)


def paint_cells(
    paints: Sequence[tuple[Outline, int]],
    placement: Placement,
    geometry: Geometry,
    levels: int,
    background: int,
) -> Layer:
    """Outlines with their levels, first painted first, to a rank per cell (see module doc)."""
    rows, columns = geometry.shape
    uncovered = np.ones((rows * SUPERSAMPLING, columns * SUPERSAMPLING), dtype=np.float64)
    area = np.zeros((levels + 1, rows, columns), dtype=np.float64)
    topmost = np.zeros((levels + 1, rows, columns), dtype=np.int64)
    # From the top paint down: each paint shows where nothing above it covers the canvas.
    for index in range(len(paints) - 1, -1, -1):
        outline, level = paints[index]
        box = outline.bounds
        window = None if box is None else cell_window(box, placement, geometry)
        if window is None:
            continue
        coverage = render_outline(outline, placement, window)
        below = uncovered[
            window.r0 * SUPERSAMPLING : window.r1 * SUPERSAMPLING,
            window.c0 * SUPERSAMPLING : window.c1 * SUPERSAMPLING,
        ]
        visible = _cell_sums(coverage * below)
        below *= 1.0 - coverage
        cells = np.s_[window.r0 : window.r1, window.c0 : window.c1]
        area[level][cells] += visible
        first_seen = (visible > 0) & (topmost[level][cells] == 0)
        topmost[level][cells][first_seen] = index + 1
    canvas = _cell_sums(uncovered)
    area[background] += canvas
    # Areas compared in steps of 2**-16 of a cell; ties go to the paint highest up.
    score = np.rint(area * 2**16) * (len(paints) + 1) + topmost
    ranks = (np.argmax(score[1:], axis=0) + 1).astype(np.int64)
    return Layer(ranks=ranks, drawn=(1.0 - canvas) >= 0.5 - 1e-9)
