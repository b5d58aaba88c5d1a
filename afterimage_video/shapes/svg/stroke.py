"""Strokes to fillable outlines: the union of convex pieces of one orientation.

fontTools' pens and FreeType fill contours; an SVG stroke is a band of
stroke-width around a path. Each path is flattened to polylines (curves cut
into pieces no longer than half the stroke width, at most ``MAX_PIECES``), and
the band is built as one quadrilateral per segment, one join piece per corner
(miter within stroke-miterlimit, else bevel; or a round disc) and caps at open
ends (butt: none, square: the end segments lengthened, round: a disc). All
pieces turn the same way, so the non-zero fill of them together is their union:
the stroke. The stroke is built in the element's own user space and then
transformed with it, as SVG specifies, so a squashed group squashes its strokes.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from fontTools.pens.basePen import BasePen
from fontTools.pens.recordingPen import replayRecording

from afterimage_video.shapes.raster.raster import PenOp, Point, point_count

MAX_PIECES = 64
# Control points of a quarter circle drawn as one cubic Bezier curve.
KAPPA = 0.5522847498307936

CAPS = ("butt", "round", "square")


@dataclass(frozen=True)
class StrokeStyle:
    width: float
    cap: str = "butt"
    join: str = "miter"
    miter_limit: float = 4.0


class TooManyPoints(Exception):
    """A stroke would need more points than its budget."""


class _FlattenPen(BasePen):  # type: ignore[misc]
    """Collects each subpath as a polyline, curves cut into short straight pieces."""

    def __init__(self, step: float, max_points: int) -> None:
        super().__init__(None)
        self.step = step
        self.budget = max_points
        self.polylines: list[tuple[list[Point], bool]] = []

    def _spend(self, points: int) -> None:
        self.budget -= points
        if self.budget < 0:
            raise TooManyPoints

    def _moveTo(self, pt: Point) -> None:
        self._spend(1)
        self.polylines.append(([pt], False))

    def _lineTo(self, pt: Point) -> None:
        self._spend(1)
        self.polylines[-1][0].append(pt)

    def _pieces(self, control: Sequence[Point]) -> int:
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(control))
        ratio = length / self.step
        # Written so that an overflowing ratio (a hairline's tiny step) takes the most pieces.
        return max(1, math.ceil(ratio)) if ratio < MAX_PIECES else MAX_PIECES

    def _curveToOne(self, pt1: Point, pt2: Point, pt3: Point) -> None:
        p0 = self._getCurrentPoint()
        n = self._pieces((p0, pt1, pt2, pt3))
        self._spend(n)
        for k in range(1, n + 1):
            t = k / n
            u = 1 - t
            a, b, c, d = u**3, 3 * u * u * t, 3 * u * t * t, t**3
            x = a * p0[0] + b * pt1[0] + c * pt2[0] + d * pt3[0]
            y = a * p0[1] + b * pt1[1] + c * pt2[1] + d * pt3[1]
            self.polylines[-1][0].append((x, y))

    def _qCurveToOne(self, pt1: Point, pt2: Point) -> None:
        p0 = self._getCurrentPoint()
        n = self._pieces((p0, pt1, pt2))
        self._spend(n)
        for k in range(1, n + 1):
            t = k / n
            u = 1 - t
            x = u * u * p0[0] + 2 * u * t * pt1[0] + t * t * pt2[0]
            y = u * u * p0[1] + 2 * u * t * pt1[1] + t * t * pt2[1]
            self.polylines[-1][0].append((x, y))

    def _closePath(self) -> None:
        points, _ = self.polylines[-1]
        self.polylines[-1] = (points, True)

    def _endPath(self) -> None:
        pass


def flatten(ops: Sequence[PenOp], step: float, max_points: int) -> list[tuple[list[Point], bool]]:
    """Subpaths as (points, closed), repeated points dropped; TooManyPoints past the budget."""
    pen = _FlattenPen(step, max_points)
    replayRecording(list(ops), pen)
    result = []
    for points, closed in pen.polylines:
        kept = [points[0]]
        for point in points[1:]:
            if math.dist(point, kept[-1]) > 1e-12:
                kept.append(point)
        if closed and len(kept) > 1 and math.dist(kept[0], kept[-1]) <= 1e-12:
            kept.pop()
        result.append((kept, closed))
    return result


def _unit(a: Point, b: Point) -> Point:
    length = math.dist(a, b)
    return (b[0] - a[0]) / length, (b[1] - a[1]) / length


def _normal(direction: Point, half: float) -> Point:
    return -direction[1] * half, direction[0] * half


def _add(p: Point, v: Point, k: float = 1.0) -> Point:
    return p[0] + k * v[0], p[1] + k * v[1]


def _segment(
    p: Point, q: Point, half: float, extend_start: float, extend_end: float
) -> list[Point]:
    d = _unit(p, q)
    start, end = _add(p, d, -extend_start), _add(q, d, extend_end)
    n = _normal(d, half)
    return [_add(start, n), _add(end, n), _add(end, n, -1), _add(start, n, -1)]


def _join(
    vertex: Point, d_in: Point, d_out: Point, half: float, style: StrokeStyle
) -> list[Point] | None:
    """The piece filling the outer gap at a corner; None when straight (or a round join)."""
    n_in, n_out = _normal(d_in, half), _normal(d_out, half)
    turn = d_out[0] * n_in[0] + d_out[1] * n_in[1]
    if abs(d_in[0] * d_out[1] - d_in[1] * d_out[0]) < 1e-12 and turn >= 0:
        return None
    side = -1.0 if turn > 0 else 1.0  # the outer side is away from the turn
    a, b = _add(vertex, n_in, side), _add(vertex, n_out, side)
    total = (n_in[0] + n_out[0], n_in[1] + n_out[1])
    length = math.hypot(*total)
    # The miter ratio (miter length / stroke width) is 1 / sin(angle / 2) = 2 half / |n_in + n_out|.
    if style.join == "miter" and length > 1e-12 and 2 * half / length <= style.miter_limit:
        tip = _add(vertex, total, side * 2 * half * half / (length * length))
        return [vertex, a, tip, b]
    return [vertex, a, b]


def _polygon_ops(points: Sequence[Point]) -> list[PenOp]:
    area = sum(
        points[i][0] * points[i - 1][1] - points[i - 1][0] * points[i][1]
        for i in range(len(points))
    )
    if abs(area) < 1e-18:
        return []
    ordered = list(points) if area < 0 else list(reversed(points))
    ops: list[PenOp] = [("moveTo", (ordered[0],))]
    ops.extend(("lineTo", (point,)) for point in ordered[1:])
    ops.append(("closePath", ()))
    return ops


def ellipse_ops(cx: float, cy: float, rx: float, ry: float) -> list[PenOp]:
    """An axis-aligned ellipse as four cubic quarters, turning the same way as `_polygon_ops`
    makes polygons."""
    kx, ky = rx * KAPPA, ry * KAPPA
    return [
        ("moveTo", ((cx + rx, cy),)),
        ("curveTo", ((cx + rx, cy + ky), (cx + kx, cy + ry), (cx, cy + ry))),
        ("curveTo", ((cx - kx, cy + ry), (cx - rx, cy + ky), (cx - rx, cy))),
        ("curveTo", ((cx - rx, cy - ky), (cx - kx, cy - ry), (cx, cy - ry))),
        ("curveTo", ((cx + kx, cy - ry), (cx + rx, cy - ky), (cx + rx, cy))),
        ("closePath", ()),
    ]


def _disc_ops(centre: Point, radius: float) -> list[PenOp]:
    return ellipse_ops(*centre, radius, radius)


def _polyline_ops(points: list[Point], closed: bool, style: StrokeStyle) -> list[PenOp]:
    half = style.width / 2
    if len(points) == 1:
        # A zero-length subpath shows only through its caps (SVG 2, "stroke-linecap").
        if style.cap == "round":
            return _disc_ops(points[0], half)
        if style.cap == "square":
            x, y = points[0]
            box = [(x - half, y - half), (x + half, y - half), (x + half, y + half)]
            return _polygon_ops([*box, (x - half, y + half)])
        return []
    if closed and len(points) == 2:
        # There and back: two 180-degree corners, which only a round join fills.
        band = _polygon_ops(_segment(points[0], points[1], half, 0.0, 0.0))
        if style.join == "round":
            band += _disc_ops(points[0], half) + _disc_ops(points[1], half)
        return band
    pairs = list(itertools.pairwise(points))
    if closed:
        pairs.append((points[-1], points[0]))
    square = half if style.cap == "square" and not closed else 0.0
    ops: list[PenOp] = []
    for index, (p, q) in enumerate(pairs):
        start = square if index == 0 else 0.0
        end = square if index == len(pairs) - 1 else 0.0
        ops += _polygon_ops(_segment(p, q, half, start, end))
    corners = range(len(pairs)) if closed else range(1, len(pairs))
    for index in corners:
        (p, vertex), (_, q) = pairs[index - 1], pairs[index]
        if style.join == "round":
            ops += _disc_ops(vertex, half)
            continue
        piece = _join(vertex, _unit(p, vertex), _unit(vertex, q), half, style)
        if piece is not None:
            ops += _polygon_ops(piece)
    if style.cap == "round" and not closed:
        ops += _disc_ops(points[0], half) + _disc_ops(points[-1], half)
    return ops


def stroke_outline(
    ops: Sequence[PenOp], style: StrokeStyle, max_points: int
) -> tuple[PenOp, ...] | None:
    """The outline of a path's stroke in the path's units; None if over `max_points` points."""
    if style.width <= 0:
        return ()
    result: list[PenOp] = []
    points_used = 0
    try:
        for points, closed in flatten(ops, style.width / 2, max_points):
            pieces = _polyline_ops(points, closed, style)
            points_used += point_count(pieces)
            if points_used > max_points:
                return None
            result += pieces
    except TooManyPoints:
        return None
    return tuple(result)
