"""Words shaped by HarfBuzz, so that any script the font covers comes out as a reader expects.

A font's character map gives one glyph a character, left to right. That is
right for the grid font and most Latin text, and wrong elsewhere: Hebrew and
Arabic run right to left, Arabic letters take joined forms (and lam-alef one
glyph), and many fonts draw "fi" or "ffi" as one ligature. HarfBuzz (through
uharfbuzz) applies the font's own rules (GSUB, GPOS) and gives the glyphs in
visual order with their advances. A word whose shaping is plain (one glyph a
character, left to right, the character map's glyphs, no positioning) keeps
the simple layout, so its letters can still go narrow; any other word is laid
out as shaped (and is not narrowed: its glyphs are no longer one a letter).
A word on the grid draws no vertical offsets (of combining marks); the lettering of cards
(lettering.py) does.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Any

import uharfbuzz as hb
from fontTools.ttLib import TTFont

Run = tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Shaped:
    run: Run  # glyph names in visual order and their pen positions, in font units
    plain: bool  # one cmap glyph a character, left to right, advances as hmtx: no shaping
    rises: tuple[float, ...] = ()  # each glyph's vertical offset (a mark's), in font units
    advance: float = 0.0  # where the pen ends: the run's width, in font units


def sfnt_data(data: bytes, font: TTFont) -> bytes:
    """The font as HarfBuzz reads it: a WOFF or WOFF2 is unpacked to plain sfnt by fontTools."""
    if data[:4] not in (b"wOFF", b"wOF2"):
        return data
    unpacked = TTFont(io.BytesIO(data))
    unpacked.flavor = None
    buffer = io.BytesIO()
    unpacked.save(buffer)
    return buffer.getvalue()


def shape(word: str, data: bytes, index: int, font: TTFont) -> Shaped:
    """The word shaped in the font (`data`, font `index` of a collection), as `font` names
    its glyphs."""
    face = hb.Face(data, index)
    buffer = hb.Buffer()
    buffer.add_str(word)
    buffer.guess_segment_properties()
    hb.shape(hb.Font(face), buffer, {})
    order = font.getGlyphOrder()
    infos: list[Any] = buffer.glyph_infos
    positions: list[Any] = buffer.glyph_positions
    x = 0.0
    run: list[tuple[str, float]] = []
    rises: list[float] = []
    for info, position in zip(infos, positions, strict=True):
        run.append((order[info.codepoint], x + position.x_offset))
        rises.append(float(position.y_offset))
        x += position.x_advance
    cmap = font.getBestCmap() or {}
    metrics = font["hmtx"].metrics
    plain = (
        len(run) == len(word)
        and [info.cluster for info in infos] == list(range(len(word)))
        and all(name == cmap.get(ord(c)) for (name, _), c in zip(run, word, strict=True))
        and all(
            p.x_offset == 0 and p.x_advance == metrics[n][0]
            for p, (n, _) in zip(positions, run, strict=True)
        )
    )
    return Shaped(tuple(run), plain, tuple(rises), x)
