"""Build the Afterimage Grid font from its glyph source.

The glyph source (``fonts/afterimage-grid.txt``) draws every character as rows
of grid cells; this module turns each ink cell into 100 x 100 font units and
writes a TrueType font whose metrics are whole cells:

- one cell = 100 units, every outline coordinate a multiple of 100;
- baseline y = 0, cap height 1000 (10 cells), x-height 700, descender -300;
- advance = ink width + 100, left side bearing 0, so a word is
  ``sum(advances) / 100 - 1`` cells wide.

A character may also have a narrow alternate (``char n narrow``), one or more
columns narrower; it goes into the font unencoded, as ``n.narrow``, for the
text layout to use in a word that is too wide for the grid otherwise.

The text renderer scales the font by its cap height, so at a cap height of 10
cells one glyph cell lands on one grid cell.

Run ``python -m afterimage_video.shapes.text.fontbuild`` in a source checkout to rebuild
``fonts/AfterimageGrid.ttf`` and its table of cells ``AfterimageGrid.cells.json``
(see :mod:`afterimage_video.shapes.text.cellface`); the build is byte-identical on every run.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fontTools.agl import UV2AGL
from fontTools.fontBuilder import FontBuilder
from fontTools.misc.timeTools import timestampFromString
from fontTools.pens.ttGlyphPen import TTGlyphPen

from afterimage_video.errors import GlyphSourceError
from afterimage_video.printable import printable
from afterimage_video.shapes.text.cellface import CellFace, CellGlyph, face_document, table_path

CELL = 100
"""Font units per grid cell."""

ROWS_ABOVE = 10
"""Rows of a glyph above the baseline: cap height and ascender."""

ROWS_BELOW = 3
"""Rows of a glyph below the baseline: the descender."""

ROWS = ROWS_ABOVE + ROWS_BELOW
X_HEIGHT_ROWS = 7

UNITS_PER_EM = ROWS_ABOVE * CELL
CAP_HEIGHT = ROWS_ABOVE * CELL
X_HEIGHT = X_HEIGHT_ROWS * CELL
ASCENDER = ROWS_ABOVE * CELL
DESCENDER = -ROWS_BELOW * CELL
# One empty cell between lines, the same as between letters.
LINE_GAP = CELL

FAMILY_NAME = "Afterimage Grid"
STYLE_NAME = "Regular"
VERSION = "1.000"
# fontTools stamps the build time into head.created/modified; a fixed date
# keeps the committed TTF equal to a fresh build.
TIMESTAMP = timestampFromString("Sat Nov  1 00:00:00 2025")

SOURCE_NAME = "afterimage-grid.txt"
FONT_NAME = "AfterimageGrid.ttf"

INK = "#"
BLANK = "."
COMMENT = ";"
HEADER = "char"
SPACE_WORD = "space"
NARROW = "narrow"
"""The variant word of a narrow alternate's header, and its glyph name's suffix."""

# .notdef (shown for characters the font lacks): a box the size of a capital.
NOTDEF_ROWS = ("#####", "#####") + ("##.##",) * 6 + ("#####", "#####") + (".....",) * ROWS_BELOW

Point = tuple[int, int]
Contour = list[Point]


@dataclass(frozen=True)
class GlyphSource:
    """One glyph as drawn in the source: rows top to bottom, '#' for ink."""

    char: str
    rows: tuple[str, ...]
    line: int
    """Line number (from 1) of the glyph's header, for error messages."""
    variant: str | None = None
    """None for the character's own glyph, NARROW for its narrow alternate."""

    @property
    def key(self) -> str:
        """How the source names the glyph, after 'char': 'n' or 'n narrow'."""
        return glyph_key(self.char, self.variant)

    @property
    def name(self) -> str:
        """The glyph's name in the font: 'n', 'zero', 'n.narrow'."""
        base = glyph_name(self.char)
        return base if self.variant is None else f"{base}.{self.variant}"

    @property
    def columns(self) -> int:
        return len(self.rows[0])

    @property
    def advance(self) -> int:
        """Advance width in font units: the ink width plus one empty cell."""
        return (self.columns + 1) * CELL


def glyph_key(char: str, variant: str | None = None) -> str:
    """The key of a glyph in a parsed source: the character, then ' narrow' for an alternate."""
    return char if variant is None else f"{char} {variant}"


def ink_cells(rows: Sequence[str]) -> frozenset[Point]:
    """Lower-left corners (x, y) of the ink cells, in cells, with y = 0 on the baseline."""
    return frozenset(
        (x, ROWS_ABOVE - 1 - r)
        for r, row in enumerate(rows)
        for x, cell in enumerate(row)
        if cell == INK
    )


# --- parsing -----------------------------------------------------------------


def _fail(line: int, message: str) -> GlyphSourceError:
    return GlyphSourceError(f"line {line}: {message}")


def _parse_header(number: int, line: str) -> tuple[str, str | None]:
    """The character and variant of a header: 'char n' -> ('n', None), 'char n narrow'."""
    words = line[len(HEADER) :].split()
    variant = words.pop() if len(words) == 2 and words[1] == NARROW else None
    argument = words[0] if len(words) == 1 else ""
    if argument == SPACE_WORD:
        return " ", variant
    if len(argument) == 1 and argument.isprintable():
        return argument, variant
    message = (
        f"expected a header 'char X' or 'char X {NARROW}' (X one character, or 'space'),"
        f" got {line!r}"
    )
    raise _fail(number, message)


def _check_row(number: int, line: str) -> str:
    for cell in line:
        if cell not in (INK, BLANK):
            message = f"unknown cell character {cell!r}; use {INK!r} for ink, {BLANK!r} for none"
            raise _fail(number, message)
    return line


Block = tuple[int, tuple[str, str | None], list[tuple[int, str]]]


def _glyph_blocks(text: str) -> Iterator[Block]:
    """Split the source into (header line, (character, variant), [(line, row)...]) blocks."""
    block: Block | None = None
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip()
        if not line or line.startswith(COMMENT):
            continue
        if line.startswith(HEADER):
            if block is not None:
                yield block
            block = (number, _parse_header(number, line), [])
        elif block is None:
            raise _fail(number, f"glyph row before the first '{HEADER} X' header")
        else:
            block[2].append((number, _check_row(number, line)))
    if block is not None:
        yield block


def _make_glyph(
    header: int, char: str, variant: str | None, rows: list[tuple[int, str]]
) -> GlyphSource:
    name = repr(glyph_key(char, variant))
    if len(rows) != ROWS:
        message = (
            f"glyph {name} has {len(rows)} rows; every glyph needs {ROWS} "
            f"({ROWS_ABOVE} above the baseline, {ROWS_BELOW} below)"
        )
        raise _fail(header, message)
    width = len(rows[0][1])
    for number, row in rows:
        if len(row) != width:
            message = f"row of glyph {name} has {len(row)} cells, its first row has {width}"
            raise _fail(number, message)
    cells = tuple(row for _, row in rows)
    has_ink = any(INK in row for row in cells)
    # Trimmed columns keep left side bearing 0 and advance = ink width + 1 cell.
    if has_ink and not (any(r[0] == INK for r in cells) and any(r[-1] == INK for r in cells)):
        message = f"glyph {name} has an empty first or last column; remove it"
        raise _fail(header, message)
    return GlyphSource(char=char, rows=cells, line=header, variant=variant)


def _check_alternates(glyphs: dict[str, GlyphSource]) -> None:
    """A narrow alternate needs its character's own glyph, and must be narrower than it."""
    for glyph in glyphs.values():
        if glyph.variant is None:
            continue
        regular = glyphs.get(glyph.char)
        if regular is None:
            message = f"narrow alternate {glyph.key!r} has no glyph {glyph.char!r} to stand for"
            raise _fail(glyph.line, message)
        if glyph.columns >= regular.columns:
            message = (
                f"narrow alternate {glyph.key!r} is {glyph.columns} cells wide, not narrower"
                f" than {glyph.char!r} ({regular.columns} cells, line {regular.line})"
            )
            raise _fail(glyph.line, message)


def parse_glyph_source(text: str) -> dict[str, GlyphSource]:
    """Glyphs of the source by key ('n', or 'n narrow' for an alternate), in source order.

    Raises GlyphSourceError, naming the line, for a malformed header, an
    unknown cell character, ragged rows, a wrong row count, a duplicate, or a
    narrow alternate without its character's glyph or no narrower than it.
    """
    glyphs: dict[str, GlyphSource] = {}
    for header, (char, variant), rows in _glyph_blocks(text):
        key = glyph_key(char, variant)
        if key in glyphs:
            first = glyphs[key].line
            raise _fail(header, f"duplicate glyph {key!r} (first defined on line {first})")
        glyphs[key] = _make_glyph(header, char, variant, rows)
    _check_alternates(glyphs)
    return glyphs


# --- outlines ----------------------------------------------------------------


def _boundary_edges(cells: frozenset[Point]) -> dict[Point, list[Point]]:
    """Edges between ink and no ink, start -> ends, clockwise (ink on the right).

    Edges shared by two ink cells cancel, which is what makes the outline one
    union with no seams between neighbouring cells.
    """
    edges: dict[Point, list[Point]] = {}
    for x, y in sorted(cells):
        sides = (
            ((x - 1, y), (x, y), (x, y + 1)),  # left side, going up
            ((x, y + 1), (x, y + 1), (x + 1, y + 1)),  # top, going right
            ((x + 1, y), (x + 1, y + 1), (x + 1, y)),  # right side, going down
            ((x, y - 1), (x + 1, y), (x, y)),  # bottom, going left
        )
        for neighbour, start, end in sides:
            if neighbour not in cells:
                edges.setdefault(start, []).append(end)
    return edges


def _next_point(edges: dict[Point, list[Point]], previous: Point, here: Point) -> Point:
    """Leave `here` turning as far right as possible.

    Where two ink cells touch only at a corner, four edges meet; taking the
    right-most turn keeps each cell's outline to itself, so contours touch
    at that point but never cross.
    """
    dx, dy = here[0] - previous[0], here[1] - previous[1]
    ends = edges[here]
    for turn in ((dy, -dx), (dx, dy), (-dy, dx)):
        candidate = (here[0] + turn[0], here[1] + turn[1])
        if candidate in ends:
            ends.remove(candidate)
            return candidate
    message = f"outline is not closed at {here}"  # unreachable for a set of cells
    raise AssertionError(message)


def _without_collinear(contour: Contour) -> Contour:
    """Keep only the corners: runs of cells become single rectangle sides."""
    corners = []
    for i, here in enumerate(contour):
        before, after = contour[i - 1], contour[(i + 1) % len(contour)]
        cross = (here[0] - before[0]) * (after[1] - here[1]) - (here[1] - before[1]) * (
            after[0] - here[0]
        )
        if cross != 0:
            corners.append(here)
    return corners


def glyph_contours(cells: frozenset[Point]) -> list[Contour]:
    """Closed contours (in cells) of the union of the cells.

    Outer contours run clockwise and holes counter-clockwise, as TrueType
    expects; either way the non-zero fill rule fills exactly the ink cells.
    """
    edges = _boundary_edges(cells)
    contours = []
    while any(edges.values()):
        start = min(point for point, ends in edges.items() if ends)
        first = min(edges[start])
        edges[start].remove(first)
        contour, previous, here = [start], start, first
        while here != start:
            contour.append(here)
            previous, here = here, _next_point(edges, previous, here)
        contours.append(_without_collinear(contour))
    return contours


def _draw_glyph(cells: frozenset[Point]) -> Any:
    pen = TTGlyphPen(None)
    for contour in glyph_contours(cells):
        pen.moveTo((contour[0][0] * CELL, contour[0][1] * CELL))
        for x, y in contour[1:]:
            pen.lineTo((x * CELL, y * CELL))
        pen.closePath()
    return pen.glyph()


# --- the font ----------------------------------------------------------------


def glyph_name(char: str) -> str:
    """The Adobe Glyph List name ('a', 'zero', 'space', ...), else 'uni' and 4 hex digits."""
    code = ord(char)
    return str(UV2AGL.get(code, f"uni{code:04X}"))


def _name_strings() -> dict[str, str]:
    ps_name = f"{FAMILY_NAME.replace(' ', '')}-{STYLE_NAME}"
    return {
        "familyName": FAMILY_NAME,
        "styleName": STYLE_NAME,
        "uniqueFontIdentifier": f"{ps_name} {VERSION}",
        "fullName": f"{FAMILY_NAME} {STYLE_NAME}",
        "version": f"Version {VERSION}",
        "psName": ps_name,
        "description": "Grid font for words seen in the retinal afterimage; 1 cell = 100 units",
        "licenseDescription": "MIT License",
    }


def _os2_values() -> dict[str, int]:
    return {
        "version": 4,
        "fsType": 0,  # installable: no embedding restrictions
        # REGULAR (bit 6) and USE_TYPO_METRICS (bit 7): line spacing comes from the typo values.
        "fsSelection": 0x00C0,
        "sTypoAscender": ASCENDER,
        "sTypoDescender": DESCENDER,
        "sTypoLineGap": LINE_GAP,
        # Windows clips what lies outside usWinAscent/usWinDescent.
        "usWinAscent": ASCENDER,
        "usWinDescent": -DESCENDER,
        "sxHeight": X_HEIGHT,
        "sCapHeight": CAP_HEIGHT,
        "yStrikeoutSize": 2 * CELL,
        "yStrikeoutPosition": 3 * CELL,
        "ulCodePageRange1": 1,  # Latin 1
    }


def build_font(source_text: str) -> bytes:
    """The TTF built from a glyph source, byte-identical for identical input."""
    glyphs = parse_glyph_source(source_text)
    # Alternates come after every encoded glyph, so those keep their glyph ids.
    ordered = sorted(glyphs.values(), key=lambda g: (g.variant is not None, ord(g.char)))
    encoded = [g for g in ordered if g.variant is None]
    names = [".notdef", *(g.name for g in ordered)]
    outlines = {".notdef": _draw_glyph(ink_cells(NOTDEF_ROWS))}
    outlines |= {g.name: _draw_glyph(ink_cells(g.rows)) for g in ordered}
    metrics = {".notdef": ((len(NOTDEF_ROWS[0]) + 1) * CELL, 0)}
    metrics |= {g.name: (g.advance, 0) for g in ordered}

    fb = FontBuilder(unitsPerEm=UNITS_PER_EM, isTTF=True)
    fb.updateHead(created=TIMESTAMP, modified=TIMESTAMP, fontRevision=float(VERSION))
    fb.setupGlyphOrder(names)
    fb.setupCharacterMap({ord(g.char): g.name for g in encoded})
    fb.setupGlyf(outlines)
    fb.setupHorizontalMetrics(metrics)
    fb.setupHorizontalHeader(ascent=ASCENDER, descent=DESCENDER, lineGap=LINE_GAP)
    fb.setupNameTable(_name_strings())
    fb.setupOS2(**_os2_values())
    fb.setupPost(underlinePosition=-2 * CELL, underlineThickness=CELL)
    out = io.BytesIO()
    fb.save(out)
    return out.getvalue()


# --- the table of cells ---------------------------------------------------------


def cell_table(font_bytes: bytes) -> CellFace:
    """What the layout reads of the font, as fontTools and FreeType read it from the TTF:
    the character map, advances, ink boxes, cap height, and each glyph's ink cells (FreeType
    at one pixel a cell, where every cell is covered wholly or not at all)."""
    from fontTools.pens.boundsPen import BoundsPen
    from fontTools.pens.freetypePen import FreeTypePen
    from fontTools.ttLib import TTFont

    from afterimage_video.shapes.text.text import cap_height

    font = TTFont(io.BytesIO(font_bytes))
    glyph_set, metrics = font.getGlyphSet(), font["hmtx"].metrics
    glyphs: dict[str, CellGlyph] = {}
    for name in font.getGlyphOrder():
        bounds = BoundsPen(glyph_set)
        glyph_set[name].draw(bounds)
        rows: tuple[str, ...] = ()
        if bounds.bounds is not None:
            xmin, ymin, xmax, ymax = bounds.bounds
            pen = FreeTypePen(glyph_set)
            glyph_set[name].draw(pen)
            scale = 1 / CELL
            transform = (scale, 0, 0, scale, -xmin * scale, -ymin * scale)
            width, height = round((xmax - xmin) * scale), round((ymax - ymin) * scale)
            covered = pen.array(width=width, height=height, transform=transform)
            rows = tuple("".join(INK if c else "." for c in row) for row in covered >= 0.5)
        glyphs[name] = CellGlyph(float(metrics[name][0]), bounds.bounds, rows)
    return CellFace(
        cap_height=cap_height(font, Path(FONT_NAME)),
        units_per_cell=CELL,
        shaping_tables="GSUB" in font or "GPOS" in font,
        character_map={code: str(name) for code, name in font.getBestCmap().items()},
        glyphs=glyphs,
    )


def cell_table_text(font_bytes: bytes) -> str:
    """The table's file (see cellface), byte-identical for identical fonts."""
    document = face_document(cell_table(font_bytes), font_bytes)
    return json.dumps(document, indent=1, sort_keys=True) + "\n"


# --- command line --------------------------------------------------------------


def _fonts_dir() -> Path:
    # The source checkout's fonts/ directory, beside the package directory.
    return Path(__file__).resolve().parents[3] / "fonts"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m afterimage_video.shapes.text.fontbuild",
        description="Build the Afterimage Grid TTF from its glyph source.",
    )
    parser.add_argument("--source", type=Path, default=_fonts_dir() / SOURCE_NAME)
    parser.add_argument("--output", type=Path, default=_fonts_dir() / FONT_NAME)
    args = parser.parse_args(argv)
    try:
        font = build_font(args.source.read_text(encoding="utf-8"))
    except (OSError, GlyphSourceError) as error:
        parser.error(printable(f"{args.source}: {error}"))
    args.output.write_bytes(font)
    print(printable(f"wrote {args.output} ({len(font)} bytes)"))
    table = table_path(args.output)
    table.write_text(cell_table_text(font), encoding="utf-8")
    print(printable(f"wrote {table}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
