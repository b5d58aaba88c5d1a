"""CSS colour values as SVG files use them (CSS Color Module Level 4, sRGB forms).

- the 148 named colours (Pillow's table of them) and ``transparent``;
- ``#rgb``, ``#rgba``, ``#rrggbb``, ``#rrggbbaa``;
- ``rgb()``/``rgba()`` (one function in CSS 4, with or without the a): three
  numbers 0..255 or three percentages separated by commas, with an optional
  fourth alpha after a comma; or, in the space-separated syntax, numbers and
  percentages mixed, then optionally ``/ alpha``;
- ``hsl()``/``hsla()``: a hue (a number of degrees, or deg, rad, grad, turn),
  saturation and lightness as percentages (numbers too in the space syntax),
  the same alpha.

Alpha is a number 0..1 or a percentage; out-of-range values are clamped, as
CSS does; ``none`` stands for 0 in the space syntax. Function names, units and
keywords are case-insensitive. Anything else is not a colour (None).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from PIL import ImageColor

from afterimage_video.errors import ShapeError

NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
COMPONENT_RE = re.compile(rf"({NUMBER})(%|deg|rad|grad|turn)?|(none)", re.IGNORECASE)
FUNCTION_RE = re.compile(r"(rgba?|hsla?)\(\s*(.*?)\s*\)", re.IGNORECASE | re.DOTALL)
HEX_RE = re.compile(r"#([0-9a-fA-F]{3,4}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})")
DEGREES = {"": 1.0, "deg": 1.0, "rad": 180 / math.pi, "grad": 0.9, "turn": 360.0}


@dataclass(frozen=True)
class Colour:
    """An sRGB colour: channels on the 0..255 scale (not necessarily whole), alpha 0..1."""

    red: float
    green: float
    blue: float
    alpha: float = 1.0


@dataclass(frozen=True)
class _Component:
    value: float
    unit: str  # "", "%", "deg", "rad", "grad", "turn" or "none"


def _clamp(value: float, low: float, high: float) -> float:
    return min(max(value, low), high)


def _component(text: str) -> _Component | None:
    match = COMPONENT_RE.fullmatch(text)
    if match is None:
        return None
    if match.group(3):
        return _Component(0.0, "none")
    value = float(match.group(1))
    if not math.isfinite(value):
        return None
    return _Component(value, (match.group(2) or "").lower())


def _alpha(part: _Component) -> float | None:
    if part.unit == "%":
        return _clamp(part.value / 100, 0.0, 1.0)
    if part.unit in ("", "none"):
        return _clamp(part.value, 0.0, 1.0)
    return None


def _channel(part: _Component) -> float | None:
    if part.unit == "%":
        return _clamp(part.value / 100 * 255, 0.0, 255.0)
    if part.unit in ("", "none"):
        return _clamp(part.value, 0.0, 255.0)
    return None


def _hue(part: _Component) -> float | None:
    if part.unit == "none":
        return 0.0
    if part.unit not in DEGREES:
        return None
    return part.value * DEGREES[part.unit]


def _percent(part: _Component, numbers_allowed: bool) -> float | None:
    """A saturation or lightness as 0..1; a plain number counts as a percentage (space syntax)."""
    if part.unit == "%" or (part.unit in ("", "none") and numbers_allowed):
        return _clamp(part.value / 100, 0.0, 1.0)
    return None


def hsl_to_rgb(hue: float, saturation: float, lightness: float) -> tuple[float, float, float]:
    """CSS Color 4's conversion: hue in degrees, saturation and lightness 0..1, RGB 0..255."""
    hue %= 360

    def channel(n: float) -> float:
        k = (n + hue / 30) % 12
        a = saturation * min(lightness, 1 - lightness)
        return 255 * (lightness - a * max(-1.0, min(k - 3, 9 - k, 1.0)))

    return channel(0), channel(8), channel(4)


def _arguments(text: str) -> tuple[list[str], str | None, bool] | None:
    """(the three components, the alpha or None, whether commas separated them)."""
    if "," in text:
        parts = [part.strip() for part in text.split(",")]
        if len(parts) not in (3, 4) or "/" in text:
            return None
        return parts[:3], parts[3] if len(parts) == 4 else None, True
    main, slash, alpha = text.partition("/")
    parts = main.split()
    if len(parts) != 3 or (slash and len(alpha.split()) != 1):
        return None
    return parts, alpha.strip() if slash else None, False


def _function(name: str, text: str) -> Colour | None:
    arguments = _arguments(text)
    if arguments is None:
        return None
    texts, alpha_text, commas = arguments
    parts = [_component(part) for part in texts]
    alpha_part = None if alpha_text is None else _component(alpha_text)
    if any(part is None for part in parts) or (alpha_text is not None and alpha_part is None):
        return None
    checked = [part for part in parts if part is not None]
    # The comma syntax has no 'none', and rgb() there takes all numbers or all percentages.
    if commas and any(part.unit == "none" for part in [*checked, alpha_part] if part):
        return None
    alpha = 1.0 if alpha_part is None else _alpha(alpha_part)
    if alpha is None:
        return None
    if name.startswith("rgb"):
        if commas and len({part.unit == "%" for part in checked}) > 1:
            return None
        channels = [_channel(part) for part in checked]
        if any(value is None for value in channels):
            return None
        red, green, blue = (value for value in channels if value is not None)
        return Colour(red, green, blue, alpha)
    hue = _hue(checked[0])
    saturation = _percent(checked[1], not commas)
    lightness = _percent(checked[2], not commas)
    if hue is None or saturation is None or lightness is None:
        return None
    return Colour(*hsl_to_rgb(hue, saturation, lightness), alpha)


def _hex(digits: str) -> Colour:
    if len(digits) in (3, 4):
        digits = "".join(digit * 2 for digit in digits)
    values = [int(digits[i : i + 2], 16) for i in range(0, len(digits), 2)]
    alpha = values[3] / 255 if len(values) == 4 else 1.0
    return Colour(values[0], values[1], values[2], alpha)


def parse_colour(text: str) -> Colour | None:
    """A CSS colour value (see module doc), or None if it is not one."""
    value = text.strip()
    lowered = value.lower()
    if lowered == "transparent":
        return Colour(0, 0, 0, 0.0)
    if lowered in ImageColor.colormap:
        red, green, blue = ImageColor.getrgb(lowered)[:3]
        return Colour(red, green, blue)
    hex_match = HEX_RE.fullmatch(value)
    if hex_match is not None:
        return _hex(hex_match.group(1))
    function = FUNCTION_RE.fullmatch(value)
    if function is not None:
        return _function(function.group(1).lower(), function.group(2))
    return None


def css_colour(text: str, what: str) -> tuple[float, float, float]:
    """A flat CSS colour's sRGB values (0..255), or an error naming where it was given."""
    colour = parse_colour(text)
    if colour is None or colour.alpha < 1:
        problem = "is partly transparent" if colour is not None else "is not a CSS colour"
        message = (
            f"{what} {text!r} {problem}; give a flat colour: a name (red), #rgb, #rrggbb,"
            " rgb(255, 0, 0) or hsl(0, 100%, 50%)"
        )
        raise ShapeError(message)
    return colour.red, colour.green, colour.blue
