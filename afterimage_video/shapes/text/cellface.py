"""The grid font as a table of cells: what a word's layout reads of a font, without the font.

The Afterimage Grid font is drawn in whole cells (one cell is 100 units, see
:mod:`afterimage_video.shapes.text.fontbuild`). Its character map, advances, ink
boxes, cap height and each glyph's ink cells are written beside it
(``AfterimageGrid.cells.json``, made from the TTF by fontTools and FreeType
when the font is built), so that a word in it is laid out without loading
fontTools, and, at a letter height where one glyph cell spans whole grid cells,
drawn without FreeType: there every glyph cell covers its grid cells wholly,
and FreeType's coverage of each is exactly 1 or 0 (tests hold the two equal).
Loading those libraries takes longer than the rest of a small render's text.

The table records the SHA-256 of the font it was made from, and is used only
while the font file is that font.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from afterimage_video.arrays import Coverage

Box = tuple[float, float, float, float]
INK = "#"
TABLE_SUFFIX = ".cells.json"


@dataclass(frozen=True)
class CellGlyph:
    """One glyph of the table: its advance, ink box and the box's cells."""

    advance: float
    box: Box | None  # the ink box in font units; None for a glyph without ink (space)
    rows: tuple[str, ...]  # the ink box's cells, top row first: INK or "."


@dataclass(frozen=True)
class CellFace:
    """A font drawn in whole cells, read from its table (see the module's doc)."""

    cap_height: float
    units_per_cell: int
    shaping_tables: bool  # GSUB or GPOS: words may shape differently from the cmap's glyphs
    character_map: Mapping[int, str]
    glyphs: Mapping[str, CellGlyph]

    def glyph(self, character: str) -> str | None:
        return self.character_map.get(ord(character))

    def has(self, name: str) -> bool:
        return name in self.glyphs

    def advance(self, name: str) -> float:
        return self.glyphs[name].advance

    def ink_box(self, name: str) -> Box | None:
        return self.glyphs[name].box

    def plain(self, word: str) -> bool:
        """Whether shaping would leave the word as the character map gives it."""
        return word.isascii() and not self.shaping_tables

    @contextlib.contextmanager
    def reading(self) -> Iterator[None]:
        yield  # a table read and checked already: nothing can fail in the drawing

    def grid_cells_per_glyph_cell(self, cells_per_unit: float) -> int | None:
        """How many grid cells a glyph cell spans at this scale, if a whole number."""
        span = cells_per_unit * self.units_per_cell
        return int(span) if span >= 1 and span == int(span) else None


def face_document(face: CellFace, font_bytes: bytes) -> dict[str, Any]:
    """The table as JSON, naming the font it describes."""
    glyphs = {
        name: {"advance": g.advance, "box": g.box, "rows": list(g.rows)}
        for name, g in face.glyphs.items()
    }
    return {
        "font_sha256": hashlib.sha256(font_bytes).hexdigest(),
        "cap_height": face.cap_height,
        "units_per_cell": face.units_per_cell,
        "shaping_tables": face.shaping_tables,
        "character_map": {str(code): name for code, name in sorted(face.character_map.items())},
        "glyphs": glyphs,
    }


def table_path(font: Path) -> Path:
    return font.with_name(font.stem + TABLE_SUFFIX)


def cell_face(font: Path) -> CellFace | None:
    """The font's cell table, if one lies beside it and was made from this very font (read
    each call: text.font_face keeps the face)."""
    try:
        document = json.loads(table_path(font).read_text(encoding="utf-8"))
        font_bytes = font.read_bytes()
    except (OSError, ValueError):
        return None
    if document.get("font_sha256") != hashlib.sha256(font_bytes).hexdigest():
        return None
    glyphs = {
        name: CellGlyph(
            float(g["advance"]), None if g["box"] is None else tuple(g["box"]), tuple(g["rows"])
        )
        for name, g in document["glyphs"].items()
    }
    return CellFace(
        cap_height=float(document["cap_height"]),
        units_per_cell=int(document["units_per_cell"]),
        shaping_tables=bool(document["shaping_tables"]),
        character_map={int(code): name for code, name in document["character_map"].items()},
        glyphs=glyphs,
    )


def stamped_coverage(
    face: CellFace,
    glyphs: tuple[tuple[str, float], ...],
    origin: tuple[float, float, int, int],
    span: int,
    shape: tuple[int, int],
) -> Coverage | None:
    """Each grid cell's coverage by the glyphs, where each glyph cell spans `span` x `span`
    grid cells; None where a glyph does not lie on whole cells (then FreeType draws).

    `origin` is (the ink box's left and top edges in font units, the grid column
    and row they lie on).
    """
    xmin, ymax, left_cell, top_cell = origin
    unit = face.units_per_cell
    cells = np.zeros(shape, dtype=np.float64)
    for name, x in glyphs:
        glyph = face.glyphs[name]
        if glyph.box is None:
            continue
        across, down = x + glyph.box[0] - xmin, ymax - glyph.box[3]
        if across % unit or down % unit:
            return None
        ink = np.array([[cell == INK for cell in row] for row in glyph.rows], dtype=np.float64)
        block = np.repeat(np.repeat(ink, span, axis=0), span, axis=1)
        top = top_cell + int(down // unit) * span
        left = left_cell + int(across // unit) * span
        bottom, right = top + block.shape[0], left + block.shape[1]
        if top < 0 or left < 0 or bottom > shape[0] or right > shape[1]:
            return None
        np.maximum(cells[top:bottom, left:right], block, out=cells[top:bottom, left:right])
    return cells
