"""Lines of text lettered into an image: the text of cards, in the package's text font.

A card (output/pictures/exhibition.py) shows a line of the user's own text, in any
language: "Fixez le centre: café, Größe". Pillow's default font has no glyph
beyond ASCII and drew the others as boxes, silently. So cards are lettered in
DejaVu Sans, shipped on purpose in fonts/ (unmodified, under the Bitstream Vera
licence, which allows shipping it with software: fonts/DejaVuSans-LICENSE.txt).
It draws Latin, Greek, Cyrillic, Armenian, Georgian, Hebrew and Arabic, among
others. Every line is shaped by HarfBuzz as `--text` words are (shaping.py):
Arabic letters joined, right-to-left scripts in visual order, marks placed,
ligatures drawn. A line mixing directions is shaped in the direction of its
first letters (as `--text`; no bidirectional reordering). A character the
font lacks is refused by name before anything is drawn, never drawn as a box.
The glyphs are drawn by FreeType (through fontTools' pen), anti-aliased.

The labels of contact sheets, the test chart and the rule-set diagrams are
drawn by Pillow, in the same font (`label_font`; Pillow's basic layout, the
same on every machine), and a character the font lacks is written as its code
(`drawable`: \u6f22), as the terminal shows a control character, never as a box.
"""

from __future__ import annotations

import io
import math
import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from afterimage_video.arrays import RGB, Coverage
from afterimage_video.errors import FontError

if TYPE_CHECKING:
    from fontTools.ttLib import TTFont


TEXT_FONT_FILE = "DejaVuSans.ttf"
TEXT_FONT_NAME = "DejaVu Sans"
SCRIPTS = "Latin, Greek, Cyrillic, Armenian, Georgian, Hebrew and Arabic"


def text_font_path() -> Path:
    """The shipped text font, beside the grid font in the package's fonts folder."""
    from afterimage_video.shapes.text.text import grid_font_path

    return grid_font_path().with_name(TEXT_FONT_FILE)


@dataclass(frozen=True)
class TextFont:
    """The text font as shaping and drawing need it: its bytes, fontTools' view, its metrics."""

    data: bytes
    font: TTFont
    characters: frozenset[int]
    units_per_em: int
    ascent: int  # above the baseline, font units
    descent: int  # below it, font units (positive)


@lru_cache(maxsize=1)
def text_font() -> TextFont:
    from fontTools.ttLib import TTFont

    path = text_font_path()
    try:
        data = path.read_bytes()
    except OSError as error:
        message = f"{path}: the package's text font cannot be read ({error.strerror}); reinstall"
        raise FontError(message) from None
    font = TTFont(io.BytesIO(data))
    hhea = font["hhea"]
    return TextFont(
        data,
        font,
        frozenset(font.getBestCmap()),
        int(font["head"].unitsPerEm),
        int(hhea.ascent),
        int(-hhea.descent),
    )


def character_named(character: str) -> str:
    """'é' -> "'é' (U+00E9 LATIN SMALL LETTER E WITH ACUTE)", as errors name a character."""
    name = unicodedata.name(character, "")
    return f"{character!r} (U+{ord(character):04X}{' ' + name if name else ''})"


def check_lettering(text: str, where: str) -> None:
    """Refuse text with a character the text font has no glyph for, naming the first one.
    Whitespace only separates words (a card's text is wrapped at it), so it needs none."""
    characters = text_font().characters
    for character in text:
        if ord(character) not in characters and not character.isspace():
            message = (
                f"{where}: no shipped font has a glyph for {character_named(character)}; cards"
                f" are lettered in {TEXT_FONT_NAME}, which draws {SCRIPTS}: give the card as"
                " a .png for other scripts"
            )
            raise FontError(message)


def _code(character: str) -> str:
    code = ord(character)
    return f"\\u{code:04x}" if code <= 0xFFFF else f"\\U{code:08x}"


def drawable(text: str) -> str:
    """The text as a label can show it: every character the text font has no glyph for
    written as its code (\\u6f22), the form in which the terminal shows escapes."""
    characters = text_font().characters
    return "".join(c if ord(c) in characters else _code(c) for c in text)


@lru_cache(maxsize=32)
def label_font(size: float) -> Any:
    """The text font as Pillow draws labels with it, at `size` px an em. Pillow's basic
    layout, not its HarfBuzz one (which it has only where libraqm is installed): a sheet
    must come out the same on every machine."""
    from PIL import ImageFont

    return ImageFont.truetype(str(text_font_path()), size, layout_engine=ImageFont.Layout.BASIC)


@dataclass(frozen=True)
class Lettered:
    """A line's ink: coverage in [0, 1] of a box, and where its pen starts and its baseline."""

    coverage: Coverage
    origin: tuple[int, int]  # (x, y) px in the box of the pen's start on the baseline
    width: float  # the pen's advance, px


def _shaped(line: str) -> Any:
    from afterimage_video.shapes.text.shaping import shape  # HarfBuzz, only for a card

    font = text_font()
    return shape(line, font.data, 0, font.font)


def line_width(line: str, size: float) -> float:
    """The line's width in px at a font size of `size` px (its em)."""
    return float(_shaped(line).advance) * size / text_font().units_per_em


def lettered_line(line: str, size: float) -> Lettered:
    """The line drawn at `size` px an em, in a box with room for every glyph's ink around it
    (half an em each side: marks and overhangs reach beyond the advance)."""
    from fontTools.pens.freetypePen import FreeTypePen
    from fontTools.pens.transformPen import TransformPen

    font = text_font()
    shaped = _shaped(line)
    scale = size / font.units_per_em
    margin = math.ceil(size / 2)
    above = math.ceil(font.ascent * scale) + margin
    below = math.ceil(font.descent * scale) + margin
    width = math.ceil(shaped.advance * scale) + 2 * margin
    glyphs = font.font.getGlyphSet()
    pen = FreeTypePen(glyphs)
    for (name, x), rise in zip(shaped.run, shaped.rises, strict=True):
        glyphs[name].draw(TransformPen(pen, (1, 0, 0, 1, x, rise)))
    # FreeType's bitmap has y up from its bottom row: the baseline lies `below` px above it.
    transform = (scale, 0, 0, scale, margin, below)
    coverage = pen.array(width=width, height=above + below, transform=transform)
    return Lettered(np.asarray(coverage, dtype=np.float64), (margin, above), shaped.advance * scale)


def wrapped(text: str, size: float, width: float) -> list[str]:
    """The text's words in lines no wider than `width` px where they can be (a word wider
    than that has a line of its own)."""
    lines: list[str] = []
    for word in text.split():
        joined = f"{lines[-1]} {word}" if lines else word
        if lines and line_width(joined, size) <= width:
            lines[-1] = joined
        else:
            lines.append(word)
    return lines or [""]


def ink_over(image: RGB, coverage: Coverage, left: int, top: int, ink: int) -> RGB:
    """`image` with the grey `ink` laid over it as `coverage` says, the box's top-left corner
    at (left, top); what falls outside the image is cut off."""
    height, width = image.shape[:2]
    x0, y0 = max(left, 0), max(top, 0)
    x1, y1 = min(left + coverage.shape[1], width), min(top + coverage.shape[0], height)
    if x0 >= x1 or y0 >= y1:
        return image
    covered = coverage[y0 - top : y1 - top, x0 - left : x1 - left, np.newaxis]
    out = image.copy()
    region = out[y0:y1, x0:x1].astype(np.float64)
    out[y0:y1, x0:x1] = np.floor(region + (ink - region) * covered + 0.5).astype(np.uint8)
    return out


def letter_lines(
    image: RGB, lines: Sequence[str], size: float, ink: int, top: int, step: int
) -> RGB:
    """The lines centred across `image`, the first one's ascent at `top`, one every `step`
    px, in the grey `ink`."""
    ascent = math.ceil(text_font().ascent * size / text_font().units_per_em)
    centre = image.shape[1] / 2
    for index, line in enumerate(lines):
        if not line.strip():
            continue
        drawn = lettered_line(line, size)
        left = round(centre - drawn.width / 2) - drawn.origin[0]
        baseline = top + index * step + ascent
        image = ink_over(image, drawn.coverage, left, baseline - drawn.origin[1], ink)
    return image
