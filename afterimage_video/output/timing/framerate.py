"""Frame rates as exact fractions: whole rates, N/D, and the NTSC rates by their decimal names.

Film and television run at N x 1000/1001 frames a second (23.976, 29.97,
59.94 ...): the decimals are names, not values, and 23.976 fps taken at its
word drifts a frame from 24000/1001 every 11.6 hours, and the cuts of a long
loop land a frame off long before that. So a rate is a Fraction
throughout, the names map to the exact rate, and every cut is computed with
it (see :func:`afterimage_video.output.timing.timeline.frame_at`).

Drop-frame timecode (HH:MM:SS;FF) exists only for 30000/1001 and its whole
multiples (59.94, 119.88): SMPTE 12M drops frame numbers there so that the
timecode keeps to the clock.
"""

from __future__ import annotations

import math
from decimal import Decimal, InvalidOperation
from fractions import Fraction

from afterimage_video.limits import MAX_FPS

NTSC = Fraction(1000, 1001)
# Each decimal name stands for its whole rate x 1000/1001 exactly.
NTSC_NAMES = {
    "23.976": 24 * NTSC,
    "23.98": 24 * NTSC,
    "29.97": 30 * NTSC,
    "47.952": 48 * NTSC,
    "47.95": 48 * NTSC,
    "59.94": 60 * NTSC,
    "119.88": 120 * NTSC,
}
# A rate's denominator at most this: the NTSC rates' 1001, and every simple fraction.
MAX_DENOMINATOR = 1001
LONGEST_TEXT = 24
ACCEPTED = (
    f"a whole number 1..{MAX_FPS}, a fraction such as 24000/1001,"
    f" or one of {', '.join(sorted(set(NTSC_NAMES) - {'23.98', '47.95'}, key=float))}"
)


def fps_problem(value: Fraction) -> str | None:
    """Why `value` is not a frame rate the tool writes; None if it is."""
    if not 1 <= value <= MAX_FPS:
        return f"is outside 1..{MAX_FPS} frames a second"
    if value.denominator > MAX_DENOMINATOR:
        return f"has a denominator over {MAX_DENOMINATOR} as a fraction; give {ACCEPTED}"
    return None


def parse_fps(text: str) -> Fraction | str:
    """'30', '24000/1001', '29.97' (= 30000/1001), '12.5' -> the exact rate; or the problem."""
    shown = text.strip()
    if len(shown) > LONGEST_TEXT:
        return f"frame rate {shown[:LONGEST_TEXT]}... is not {ACCEPTED}"
    if shown in NTSC_NAMES:
        return NTSC_NAMES[shown]
    value = _fraction(shown)
    if value is None:
        return f"frame rate {shown!r} is not {ACCEPTED}"
    problem = fps_problem(value)
    return f"frame rate {shown} {problem}" if problem else value


def _fraction(text: str) -> Fraction | None:
    numerator, slash, denominator = text.partition("/")
    try:
        if slash:
            if not (numerator.isdigit() and denominator.isdigit()) or int(denominator) == 0:
                return None
            return Fraction(int(numerator), int(denominator))
        number = Decimal(text)
    except (InvalidOperation, ValueError):
        return None
    return Fraction(number) if number.is_finite() else None


def toml_fps(value: object) -> Fraction | str:
    """A preset's `fps`: a number (23.976 as its name) or a string such as "24000/1001"."""
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        return f"frame rate {value!r} is not {ACCEPTED}"
    if isinstance(value, float) and not math.isfinite(value):
        return f"frame rate {value!r} is not {ACCEPTED}"
    return parse_fps(value if isinstance(value, str) else repr(value))


def fps_text(fps: Fraction) -> str:
    """'30' or '24000/1001': how ffmpeg and a reader both take the rate exactly."""
    return str(fps.numerator) if fps.denominator == 1 else f"{fps.numerator}/{fps.denominator}"


def fps_shown(fps: Fraction) -> str:
    """'30' or '23.976 (24000/1001)': the rate as people name it, and exactly."""
    if fps.denominator == 1:
        return str(fps.numerator)
    return f"{float(fps):.5g} ({fps_text(fps)})"


def fps_number(fps: Fraction) -> int | float:
    """The manifest's `fps`: a whole number where the rate is whole."""
    return fps.numerator if fps.denominator == 1 else float(fps)


def fps_rational(fps: Fraction) -> list[int]:
    return [fps.numerator, fps.denominator]


def frame_duration_ticks(fps: Fraction) -> tuple[int, int]:
    """A container time scale and the ticks one frame lasts in it, both whole numbers.

    The scale is the rate's numerator, times 1000 where that is small (30 fps:
    30000 ticks, 1000 a frame; 24000/1001: 24000 ticks, 1001 a frame), so that
    every frame lasts the same whole number of ticks.
    """
    grow = 1000 if fps.numerator < 1000 else 1
    return fps.numerator * grow, fps.denominator * grow


def drop_frame_problem(fps: Fraction) -> str | None:
    """Why drop-frame timecode does not fit `fps`; None where it does."""
    base = fps / (30 * NTSC)
    if fps.denominator == 1001 and base.denominator == 1:
        return None
    return (
        f"drop-frame timecode (HH:MM:SS;FF) exists only at 29.97 (30000/1001) fps and its"
        f" multiples (59.94, 119.88), not at {fps_shown(fps)} fps;"
        " give HH:MM:SS:FF (non-drop)"
    )
