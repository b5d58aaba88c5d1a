"""The bounds on every number a command line or preset gives, in one place.

Each bound keeps a run finite and its memory sane, or is a file format's own
range. A check returns the problem in words (None when the value is fine), so
that the caller can say where the value came from: an option (``--seed``) or a
preset's file and key.

- seed: 0..2**63 - 1 (numpy's generators take non-negative seeds; 64 bits is plenty)
- image: 16..8192 px a side (an 8192 x 8192 render peaks at about 1.4 GB)
- square m: 1 px up to the image's shorter side; blur n: 1..m
- letter height: a finite number of cells, more than 0 and at most 8192
- frame rate: 1..240 frames a second
- durations: finite, each image at least one frame and at most 1 hour, the
  whole output (an MP4's plays included) at most 24 hours
- plays (--loop): 0..65536; a GIF's loop field is 16 bits (repeats after the first play)
- crf: 0..51, x264's range
- viewing (DPI@CM): more than 0 and at most 10000 pixels per inch (phones have about
  500) and more than 0 and at most 10000 cm (100 m, a hall); the scale must leave the
  paper's 25-px square at least 1 px, and what it scales stays within the bounds above
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from fractions import Fraction

MAX_SEED = 2**63 - 1
MIN_SIDE = 16
MAX_SIDE = 8192
MAX_FPS = 240
MAX_SEGMENT_SECONDS = Fraction(3600)
MAX_TOTAL_SECONDS = Fraction(24 * 3600)
SHORTEST_SECONDS = Fraction(1, MAX_FPS)  # one frame at the highest frame rate
MAX_PLAYS = 2**16
MAX_CRF = 51
MAX_LETTER_HEIGHT = float(MAX_SIDE)
MAX_DPI = 10000
MAX_DISTANCE_CM = 10000
# Digits past which a whole number is out of every range here; int() of a much longer
# text is slow or refused, so such a text is never converted.
LONGEST_WHOLE = 30


@dataclass(frozen=True)
class WholeRange:
    """low..high and the reason for the bound, for whole-number options and keys."""

    noun: str
    low: int
    high: int
    why: str
    unit: str = ""

    def problem(self, value: object) -> str | None:
        """'seed -1 is outside 0..9223372036854775807 (...)', or None if `value` is fine."""
        if isinstance(value, bool) or not isinstance(value, int):
            return f"{self.noun} {value!r} is not a whole number"
        if self.low <= value <= self.high:
            return None
        return self.outside(str(value))

    def outside(self, shown: str) -> str:
        unit = self.unit
        return f"{self.noun} {shown}{unit} is outside {self.low}..{self.high}{unit} ({self.why})"

    def parse(self, text: str) -> int | str:
        """A whole number in decimal digits (signed or not) within the range, or the problem."""
        digits = text.strip().removeprefix("-").removeprefix("+")
        if not (digits.isascii() and digits.isdigit()):
            return self._written_otherwise(text)
        if len(digits) > LONGEST_WHOLE:
            return self.outside(f"{text.strip()[:LONGEST_WHOLE]}... ({len(digits)} digits)")
        value = int(text)
        return self.problem(value) or value

    def _written_otherwise(self, text: str) -> str:
        """A whole number written as a decimal or with an exponent ('1e9', '30.0') is said
        to be out of range where it is, not to be no whole number; within the range it is
        still refused, since the option takes digits."""
        try:
            number = Decimal(text.strip())
        except InvalidOperation:
            number = Decimal("NaN")
        if number.is_finite() and not self.low <= number <= self.high:
            shown = (
                text.strip() if len(text.strip()) <= LONGEST_WHOLE else f"{text[:LONGEST_WHOLE]}..."
            )
            return self.outside(shown)
        return f"{self.noun} {text!r} is not a whole number"


SEED = WholeRange("seed", 0, MAX_SEED, "a seed is a whole number from 0 to 2**63 - 1")
SIDE = WholeRange(
    "side", MIN_SIDE, MAX_SIDE, f"images are {MIN_SIDE} to {MAX_SIDE} px a side", " px"
)
SQUARE = WholeRange("square size", 1, MAX_SIDE, "at most the image's shorter side", " px")
BLUR = WholeRange("blur", 1, MAX_SIDE, "1 leaves the trigger sharp; at most the square m", " px")
FPS = WholeRange("frame rate", 1, MAX_FPS, "whole frames a second")
PLAYS = WholeRange(
    "loop", 0, MAX_PLAYS, f"0: a GIF forever; a GIF's 16-bit loop field allows {MAX_PLAYS} plays"
)
CELLS = WholeRange("cells", 1, MAX_SIDE, f"a grid has at most {MAX_SIDE} cells a side")
# A jsPsych study measures the refresh over this many frames before every showing.
REFRESH_SAMPLES = WholeRange(
    "refresh samples", 10, 600, "animation frames: at least 10, at most 10 s at 60 Hz"
)


def _finite(value: float) -> bool:
    # A TOML integer has any number of digits: math.isfinite(10**400) would overflow.
    return isinstance(value, int) or math.isfinite(value)


def _number_text(value: float) -> str:
    """%g of a TOML number; an integer beyond a float's range in decimal."""
    return fraction_text(Fraction(value)) if isinstance(value, int) else f"{value:g}"


def crf_problem(value: object) -> str | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"crf {value!r} is not a number"
    if not _finite(value) or not 0 <= value <= MAX_CRF:
        shown = _number_text(value)
        return f"crf {shown} is outside 0..{MAX_CRF}, x264's quality range (lower is better)"
    return None


# The grid font's capitals are 10 squares high: a word's default height, in cells.
DEFAULT_LETTER_HEIGHT = 10.0


def letter_height_problem(value: object) -> str | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"letter height {value!r} is not a number of cells"
    if not _finite(value) or not 0 < value <= MAX_LETTER_HEIGHT:
        return (
            f"letter height {_number_text(value)} must be a number of cells more than 0 and at most"
            f" {MAX_SIDE} (a grid has at most {MAX_SIDE} cells a side)"
        )
    return None


def fraction_text(value: Fraction, digits: int = 6) -> str:
    """A fraction as %g shows a float; one beyond a float's range (1e400, 1e-400) in decimal,
    where float() would overflow or show a tiny value as 0."""
    try:
        shown = float(value)
    except OverflowError:
        shown = 0.0
    if shown != 0 or value == 0:
        return f"{shown:.{digits}g}"
    return f"{(Decimal(value.numerator) / Decimal(value.denominator)).normalize():.{digits}g}"


def dpi_problem(value: Fraction) -> str | None:
    if not 0 < value <= MAX_DPI:
        return (
            f"pixel density {fraction_text(value)} ppi must be more than 0 and at most"
            f" {MAX_DPI} ppi"
            " (a laptop has about 100 to 250, a phone about 500)"
        )
    return None


def distance_problem(value: Fraction) -> str | None:
    if not 0 < value <= MAX_DISTANCE_CM:
        return (
            f"viewing distance {fraction_text(value)} cm must be more than 0 and at most"
            f" {MAX_DISTANCE_CM} cm ({MAX_DISTANCE_CM // 100} m)"
        )
    return None


def seconds_problem(value: Fraction) -> str | None:
    """Whether one image's duration is within the bounds (one frame at 240 fps .. 1 hour).

    The words leave out the value: 'must be more than 0 s', for the caller to say
    which value and where it came from.
    """
    if value <= 0:
        return "must be more than 0 s"
    if value < SHORTEST_SECONDS:
        return f"is shorter than one frame at any frame rate (1/{MAX_FPS} s at {MAX_FPS} fps)"
    if value > MAX_SEGMENT_SECONDS:
        return (
            f"is more than {seconds_text(MAX_SEGMENT_SECONDS)} s (1 hour),"
            " the longest an image is shown"
        )
    return None


def parse_seconds(text: str) -> Fraction | str:
    """'1.5' -> 3/2 exactly (decimal, not binary floating point); or the problem in words."""
    try:
        number = Decimal(text.strip())
    except InvalidOperation:
        return "is not a number of seconds, e.g. 20 or 1.5"
    if not number.is_finite():
        return "is not a finite number of seconds"
    # Compared as decimals first: turning 1e999999 into a fraction would take forever.
    if number <= 0:
        value = Fraction(0)
    elif number > MAX_SEGMENT_SECONDS.numerator:
        value = MAX_SEGMENT_SECONDS + 1  # stands for any longer value: the same words
    elif number < Decimal("0.004"):  # below one frame at 240 fps (1/240 s = 0.00417 s)
        value = SHORTEST_SECONDS / 2
    else:
        value = Fraction(number)
    return seconds_problem(value) or value


def number_seconds(value: object) -> Fraction | str:
    """A TOML number of seconds -> its exact decimal value; or the problem in words."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return "is not a number of seconds"
    if isinstance(value, float) and not math.isfinite(value):
        return "is not a finite number of seconds"
    return parse_seconds(str(value))


def seconds_text(value: Fraction) -> str:
    return f"{float(value):g}"


def total_text(seconds: Fraction) -> str:
    """'90000 s (25 hours)': a long time in words someone can picture."""
    return f"{seconds_text(seconds)} s ({float(seconds / 3600):.4g} hours)"


MAX_TOTAL_TEXT = f"{MAX_TOTAL_SECONDS / 3600} hours"
