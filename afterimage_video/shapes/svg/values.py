"""SVG's values: numbers, lengths and their units, transform lists, colours, opacity.

Each turns an attribute's or declaration's text into a number (or a
transform, or a lightness), or refuses it with an error naming the element and
the value. Apart because the style cascade, the geometry and the tree walk all
read values, and none of this depends on where in the tree a value stands.
"""

from __future__ import annotations

import itertools
import math
import re

from fontTools.misc.transform import Transform

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.lightness import rgb_lightness
from afterimage_video.shapes.svg.csscolour import parse_colour
from afterimage_video.shapes.svg.xml import Node, short

UNITS = {"": 1.0, "px": 1.0, "in": 96.0, "cm": 96 / 2.54, "mm": 96 / 25.4, "pt": 4 / 3, "pc": 16.0}
NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
NUMBER_RE = re.compile(NUMBER)
LENGTH_RE = re.compile(rf"\s*({NUMBER})\s*([a-z]*)\s*")
TRANSFORM_RE = re.compile(r"\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^()]*)\)\s*,?")


def more_numbers_than(text: str, limit: int) -> bool:
    """Whether `text` holds more than `limit` numbers, counted without keeping them (a 4 MiB
    attribute can hold two million)."""
    return sum(1 for _ in itertools.islice(NUMBER_RE.finditer(text), limit + 1)) > limit


def numbers(text: str, where: str, what: str) -> list[float]:
    """Numbers separated by spaces and/or commas (SVG also allows '10-5' for 10, -5)."""
    if NUMBER_RE.sub(" ", text).strip(" \t\r\n,"):
        message = f"{where}: {what} {short(text)!r} is not a list of numbers"
        raise ShapeError(message)
    values = [float(token) for token in NUMBER_RE.findall(text)]
    if not all(math.isfinite(value) for value in values):
        message = f"{where}: {what} {short(text)!r} has a number too large"
        raise ShapeError(message)
    return values


def length(text: str, where: str, what: str) -> float:
    """A length in user units: a number, optionally px, in, cm, mm, pt or pc (96 px an inch)."""
    match = LENGTH_RE.fullmatch(text)
    if match is None or match.group(2) not in UNITS:
        message = (
            f"{where}: {what}={short(text)!r} is not a length (a number, optionally"
            " followed by px, mm, cm, in, pt or pc; % only for shape geometry in a drawing"
            " with a viewBox or a width and height; em is not supported)"
        )
        raise ShapeError(message)
    value = float(match.group(1)) * UNITS[match.group(2)]
    if not math.isfinite(value):
        message = f"{where}: {what}={short(text)!r} is too large"
        raise ShapeError(message)
    return value


Viewport = tuple[float, float, float, float]
HORIZONTAL = frozenset({"x", "width", "cx", "rx", "x1", "x2"})
VERTICAL = frozenset({"y", "height", "cy", "ry", "y1", "y2"})


def _percent_base(key: str, viewport: Viewport) -> float:
    """What 100% of a geometry attribute is: the viewport's width, height or normalised diagonal."""
    width, height = viewport[2] - viewport[0], viewport[3] - viewport[1]
    if key in HORIZONTAL:
        return width
    if key in VERTICAL:
        return height
    return math.sqrt((width * width + height * height) / 2)


def attribute(
    node: Node, key: str, where: str, default: float | None, viewport: Viewport | None = None
) -> float | None:
    text = node.attrs.get(key)
    if text is None or text.strip() == "auto":
        return default
    stripped = text.strip()
    if stripped.endswith("%") and viewport is not None and NUMBER_RE.fullmatch(stripped[:-1]):
        # e.g. the usual background <rect width="100%" height="100%"/>
        return float(stripped[:-1]) / 100 * _percent_base(key, viewport)
    return length(text, where, key)


def non_negative(
    node: Node, key: str, where: str, default: float | None, viewport: Viewport | None = None
) -> float | None:
    value = attribute(node, key, where, default, viewport)
    if value is not None and value < 0:
        message = f"{where}: {key}={node.attrs[key]!r} must not be negative"
        raise ShapeError(message)
    return value


def _transform_step(name: str, args: list[float], where: str, text: str) -> Transform:
    counts = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3)}
    allowed = counts.get(name, (1,))
    if len(args) not in allowed:
        takes = " or ".join(str(count) for count in allowed)
        plural = "" if allowed == (1,) else "s"
        message = f"{where}: transform {short(text)!r}: {name} takes {takes} number{plural}"
        raise ShapeError(f"{message}, not {len(args)}")
    if name == "matrix":
        return Transform(*args)
    if name == "translate":
        return Transform(1, 0, 0, 1, args[0], args[1] if len(args) > 1 else 0.0)
    if name == "scale":
        return Transform(args[0], 0, 0, args[-1], 0, 0)
    angle = math.radians(args[0])
    if name == "rotate":
        cx, cy = (args[1], args[2]) if len(args) == 3 else (0.0, 0.0)
        return Transform().translate(cx, cy).rotate(angle).translate(-cx, -cy)
    if name == "skewX":
        return Transform(1, 0, math.tan(angle), 1, 0, 0)
    return Transform(1, math.tan(angle), 0, 1, 0, 0)


def parse_transform(text: str, where: str) -> Transform:
    """An SVG transform list; 'a b' applies b first, then a, as in SVG."""
    result = Transform()
    position = 0
    stripped = text.strip()
    while position < len(stripped):
        match = TRANSFORM_RE.match(stripped, position)
        if match is None:
            message = (
                f"{where}: transform {short(text)!r} is not a list of matrix(), translate(),"
                " scale(), rotate(), skewX() or skewY()"
            )
            raise ShapeError(message)
        args = numbers(match.group(2), where, "transform")
        result = result.transform(_transform_step(match.group(1), args, where, text))
        position = match.end()
    if not all(math.isfinite(value) for value in result):
        message = f"{where}: transform {short(text)!r} is too large"
        raise ShapeError(message)
    return result


def colour_lightness(text: str, where: str, what: str) -> float | None:
    """A flat colour's lightness, None for none, transparent or alpha 0 (see :mod:`csscolour`)."""
    colour = flat_colour(text, where, what)
    return None if colour is None else rgb_lightness(*colour)


def flat_colour(text: str, where: str, what: str) -> tuple[float, float, float] | None:
    """A flat colour's sRGB values on the 0..255 scale, None for none, transparent or alpha 0;
    a gradient, a partly transparent colour or no colour at all is refused."""
    value = text.strip()
    if value.lower() == "none":
        return None
    if value.lower().startswith("url("):
        message = (
            f"{where}: {what} {short(value)!r} (a gradient or pattern) is not supported;"
            " a level is a flat colour"
        )
        raise ShapeError(message)
    colour = parse_colour(value)
    if colour is None:
        message = (
            f"{where}: {what} {short(value)!r} is not a colour (a name, #rgb, #rrggbb,"
            " rgb(), rgba(), hsl() or hsla())"
        )
        raise ShapeError(message)
    if colour.alpha == 0:
        return None
    if colour.alpha < 1:
        message = f"{where}: {what} {short(value)!r} is partly transparent; use a flat colour"
        raise ShapeError(message)
    return colour.red, colour.green, colour.blue


def opacity(text: str, where: str, what: str) -> float:
    """0 or 1 (a number or a percentage); anything between cannot be a flat level."""
    value = text.strip()
    scale = 100.0 if value.endswith("%") else 1.0
    number = value.rstrip("%").strip()
    if not NUMBER_RE.fullmatch(number):
        message = f"{where}: {what}={short(value)!r} is not a number"
        raise ShapeError(message)
    clamped = min(max(float(number) / scale, 0.0), 1.0)
    if 0 < clamped < 1:
        message = (
            f"{where}: {what}={value} is partial opacity, which has no level; use 0 or 1"
            " and a lighter or darker colour instead"
        )
        raise ShapeError(message)
    return clamped
