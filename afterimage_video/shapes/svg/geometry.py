"""The shapes' outlines as pen operations in user units (y down), before any transform.

rect (rounded too), circle, ellipse, line, polyline and polygon are drawn here;
fontTools' svgLib parses a path's data (every command, arcs as cubic curves).
Apart because a shape's geometry depends only on its own attributes and the
viewport (for percentages), not on style or the tree.
"""

from __future__ import annotations

import math

from fontTools.pens.recordingPen import RecordingPen
from fontTools.svgLib.path import parse_path
from fontTools.svgLib.path.arc import EllipticalArc

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.raster.raster import MAX_OUTLINE_POINTS, PenOp, Point
from afterimage_video.shapes.svg.stroke import KAPPA, ellipse_ops
from afterimage_video.shapes.svg.values import (
    Viewport,
    attribute,
    more_numbers_than,
    non_negative,
    numbers,
)
from afterimage_video.shapes.svg.xml import Node, short


def _polygon(points: list[Point], closed: bool) -> list[PenOp]:
    ops: list[PenOp] = [("moveTo", (points[0],))]
    ops.extend(("lineTo", (point,)) for point in points[1:])
    ops.append(("closePath", ()) if closed else ("endPath", ()))
    return ops


def _rect(node: Node, where: str, viewport: Viewport | None) -> list[PenOp]:
    x = attribute(node, "x", where, 0.0, viewport) or 0.0
    y = attribute(node, "y", where, 0.0, viewport) or 0.0
    width = non_negative(node, "width", where, None, viewport)
    height = non_negative(node, "height", where, None, viewport)
    if not width or not height:
        return []  # a rectangle of zero (or no) width or height is not drawn
    rx = non_negative(node, "rx", where, None, viewport)
    ry = non_negative(node, "ry", where, None, viewport)
    rx, ry = (rx if rx is not None else ry) or 0.0, (ry if ry is not None else rx) or 0.0
    rx, ry = min(rx, width / 2), min(ry, height / 2)
    if rx == 0 or ry == 0:
        corners = [(x, y), (x + width, y), (x + width, y + height), (x, y + height)]
        return _polygon(corners, closed=True)
    kx, ky = rx * KAPPA, ry * KAPPA
    right, bottom = x + width, y + height
    return [
        ("moveTo", ((x + rx, y),)),
        ("lineTo", ((right - rx, y),)),
        ("curveTo", ((right - rx + kx, y), (right, y + ry - ky), (right, y + ry))),
        ("lineTo", ((right, bottom - ry),)),
        ("curveTo", ((right, bottom - ry + ky), (right - rx + kx, bottom), (right - rx, bottom))),
        ("lineTo", ((x + rx, bottom),)),
        ("curveTo", ((x + rx - kx, bottom), (x, bottom - ry + ky), (x, bottom - ry))),
        ("lineTo", ((x, y + ry),)),
        ("curveTo", ((x, y + ry - ky), (x + rx - kx, y), (x + rx, y))),
        ("closePath", ()),
    ]


def _circle_or_ellipse(node: Node, where: str, viewport: Viewport | None) -> list[PenOp]:
    cx = attribute(node, "cx", where, 0.0, viewport) or 0.0
    cy = attribute(node, "cy", where, 0.0, viewport) or 0.0
    if node.tag == "circle":
        rx = ry = non_negative(node, "r", where, None, viewport)
    else:
        rx = non_negative(node, "rx", where, None, viewport)
        ry = non_negative(node, "ry", where, None, viewport)
        rx, ry = (rx if rx is not None else ry), (ry if ry is not None else rx)
    if not rx or not ry:
        return []
    return ellipse_ops(cx, cy, rx, ry)


def _points(node: Node, where: str, viewport: Viewport | None) -> list[PenOp]:
    text = node.attrs.get("points", "")
    # Two numbers a point: more than this can never fit one outline, so refuse them unparsed.
    if more_numbers_than(text, 2 * MAX_OUTLINE_POINTS):
        message = f"{where}: more than {MAX_OUTLINE_POINTS:,} points; simplify it"
        raise ShapeError(message)
    values = numbers(text, where, "points")
    if len(values) % 2:
        message = f"{where}: points has an odd count of numbers ({len(values)}); give x,y pairs"
        raise ShapeError(message)
    if not values:
        return []
    points = list(zip(values[::2], values[1::2], strict=True))
    return _polygon(points, closed=node.tag == "polygon")


def _line(node: Node, where: str, viewport: Viewport | None) -> list[PenOp]:
    ends = [attribute(node, key, where, 0.0, viewport) or 0.0 for key in ("x1", "y1", "x2", "y2")]
    return _polygon([(ends[0], ends[1]), (ends[2], ends[3])], closed=False)


class _Arc(EllipticalArc):  # type: ignore[misc]  # fontTools has no type hints
    """svgLib's arc as SVG's implementation notes define the out-of-range cases: a zero radius
    is a straight line to the end point (svgLib draws nothing), and radii too small to reach it
    are scaled up first, so that radii like 1e-300 do not underflow when squared."""

    def __init__(
        self,
        current_point: complex,
        rx: float,
        ry: float,
        rotation: float,
        large: bool,
        sweep: bool,
        target_point: complex,
    ) -> None:
        half_chord = abs(target_point - current_point) / 2
        largest = max(abs(rx), abs(ry))
        if 0 < largest < half_chord:
            # Too small either way: the notes scale both radii until the arc just reaches, so
            # a common factor first changes nothing but the rounding.
            rx, ry = rx * (half_chord / largest), ry * (half_chord / largest)
        super().__init__(current_point, rx, ry, rotation, large, sweep, target_point)

    def draw(self, pen: RecordingPen) -> None:
        if not (self.rx and self.ry):
            end = self.target_point
            if end != self.current_point:
                pen.lineTo((end.real, end.imag))
            return
        super().draw(pen)


def _path(node: Node, where: str, viewport: Viewport | None) -> list[PenOp]:
    data = node.attrs.get("d", "").strip()
    if not data or data == "none":
        return []
    # Every path command's numbers give at least 3/7 as many points (an arc: 7 numbers,
    # 3 or more points), so more numbers than this can never fit one outline: refuse
    # them before parsing.
    if more_numbers_than(data, 3 * MAX_OUTLINE_POINTS):
        message = f"{where}: more than {MAX_OUTLINE_POINTS:,} points in one path; simplify it"
        raise ShapeError(message)
    pen = RecordingPen()
    try:
        parse_path(data, pen, arc_class=_Arc)
    except (ZeroDivisionError, OverflowError):
        # Only arcs compute: their radii squared underflow to 0 or overflow to infinity.
        message = (
            f"{where}: an arc (A or a) has radii too small or too large to draw; give radii"
            " nearer the size of the drawing"
        )
        raise ShapeError(message) from None
    except (ValueError, IndexError, TypeError) as error:
        message = f"{where}: bad path data: {short(str(error))}"
        raise ShapeError(message) from None
    # svgLib's points are pairs of floats already.
    ops: list[PenOp] = [(op, tuple(args)) for op, args in pen.value]
    if not math.isfinite(sum(v for _, args in ops for point in args for v in point)):
        message = f"{where}: path data has a number too large"
        raise ShapeError(message)
    return ops


GEOMETRY = {
    "rect": _rect,
    "circle": _circle_or_ellipse,
    "ellipse": _circle_or_ellipse,
    "line": _line,
    "polyline": _points,
    "polygon": _points,
    "path": _path,
}
