"""How large the quads are, and how far away: the visual angle the sequence was made for.

An image w px wide shown at D pixels per inch from C cm is w / D x 2.54 cm wide and
subtends 2 atan(width / 2C). A quad that subtends the same angle from d metres is
d x width / C wide (similar triangles; no tangent needed). The paper's 800 px at 98 dpi
from 60 cm is 20.73 cm, 19.6 degrees, so 0.3455 m at 1 m. Without --viewing or --display,
the image is taken to be shown as the paper showed its own: at 98 dpi from 60 cm.

glTF's viewer looks down -Z from the origin with +Y up, in metres: the quads stand in the
plane z = -d, centred on the line of sight, facing +Z.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.rendering.viewing import CM_PER_INCH, PAPER_DISTANCE_CM, PAPER_DPI, Viewing

DEFAULT_DISTANCE_M = Fraction(1)
# Nearer than 10 cm no headset focuses; beyond 100 m a quad of the paper's angle is a wall
# 35 m wide, and single-precision positions lose the millimetre.
MIN_DISTANCE_M = Fraction(1, 10)
MAX_DISTANCE_M = Fraction(100)
DISTANCE_FLAG = "--xr-distance"
_METRES = re.compile(r"\s*(\d+(?:\.\d*)?|\.\d+)\s*(?:m)?\s*", re.ASCII)
PAPER_VIEWING = Viewing(Fraction(PAPER_DPI), Fraction(PAPER_DISTANCE_CM))


@dataclass(frozen=True)
class Quad:
    """A quad's size and place: `width_m` x `height_m` at `distance_m` in front of the eye."""

    width_m: float
    height_m: float
    distance_m: float

    @property
    def degrees(self) -> tuple[float, float]:
        """The visual angles of its width and height from the origin."""
        return (
            _subtended(self.width_m, self.distance_m),
            _subtended(self.height_m, self.distance_m),
        )


def _subtended(length: float, distance: float) -> float:
    return math.degrees(2 * math.atan(length / (2 * distance)))


def quad_for(size: tuple[int, int], viewing: Viewing | None, distance_m: Fraction) -> Quad:
    """The quad that shows an image of `size` px at the angle it subtends on the display."""
    shown = viewing or PAPER_VIEWING
    width_px, height_px = size

    def metres(pixels: int) -> float:
        length_cm = pixels / shown.dpi * CM_PER_INCH
        return float(distance_m * length_cm / shown.distance_cm)

    return Quad(metres(width_px), metres(height_px), float(distance_m))


def parse_distance(text: str) -> Fraction:
    """'1', '0.6', '2.5m' -> metres, exactly (decimal text), within the bounds."""
    match = _METRES.fullmatch(text)
    if match is None or len(text) > 40:
        message = f"{DISTANCE_FLAG} {text[:40]!r}: give the distance in metres, e.g. 1 or 0.6"
        raise InputError(message)
    distance = Fraction(Decimal(match.group(1)))
    if not MIN_DISTANCE_M <= distance <= MAX_DISTANCE_M:
        message = (
            f"{DISTANCE_FLAG} {text.strip()}: the quads stand {float(MIN_DISTANCE_M):g}.."
            f"{float(MAX_DISTANCE_M):g} m from the viewer"
        )
        raise InputError(message)
    return distance


def scene_entry(quad: Quad, viewing: Viewing | None, size: tuple[int, int]) -> dict[str, Any]:
    """The manifest's and the scene's own account of the geometry."""
    shown = viewing or PAPER_VIEWING
    width_deg, height_deg = quad.degrees
    return {
        "distance_m": quad.distance_m,
        "quad_m": [round(quad.width_m, 6), round(quad.height_m, 6)],
        "degrees": [round(width_deg, 4), round(height_deg, 4)],
        "size": list(size),
        "viewing": shown.text,
    }
