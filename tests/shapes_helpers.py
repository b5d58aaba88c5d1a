"""Shared by the shape tests: a small grid, golden files, SVG and font fixtures made on the spot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from fontTools.fontBuilder import FontBuilder
from fontTools.pens.ttGlyphPen import TTGlyphPen

from afterimage_video.grid import Geometry
from afterimage_video.shapes.grids.asciigrid import parse_rank_grid

HERE = Path(__file__).parent
DATA = HERE / "data"
GOLDEN = HERE / "golden"

# 200 x 160 px at m = 10: 20 x 16 cells, the crosshair on the corner between columns 9 | 10
# and rows 7 | 8. The test drawings are 20 x 16 units, so at fit 20 one unit is one cell.
SMALL = Geometry(200, 160, 10)


def golden(name: str) -> np.ndarray:
    return parse_rank_grid((GOLDEN / name).read_text(encoding="utf-8"), name)


def write_svg(
    folder: Path, body: str, name: str = "drawing.svg", view_box: str = "0 0 20 16"
) -> Path:
    path = folder / name
    path.write_text(
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{view_box}">{body}</svg>',
        encoding="utf-8",
    )
    return path


def bar_font(path: Path, width: int = 200, advance: int = 300, family: str = "Bars") -> Path:
    """A font whose only letter, 'I', is a bar `width` x 1000 units, on a cap height of 1000.

    At letter height 10 a unit is 1/100 cell, so the bar covers whole cells and tests depend
    on no installed font.
    """
    builder = FontBuilder(1000, isTTF=True)
    builder.setupGlyphOrder([".notdef", "I"])
    builder.setupCharacterMap({ord("I"): "I"})
    pen = TTGlyphPen(None)
    for x, y in ((0, 0), (0, 1000), (width, 1000), (width, 0)):
        (pen.moveTo if (x, y) == (0, 0) else pen.lineTo)((x, y))
    pen.closePath()
    builder.setupGlyf({".notdef": TTGlyphPen(None).glyph(), "I": pen.glyph()})
    builder.setupHorizontalMetrics({".notdef": (advance, 0), "I": (advance, 0)})
    builder.setupHorizontalHeader(ascent=1000, descent=0)
    builder.setupOS2(sCapHeight=1000, sTypoAscender=1000, usWinAscent=1000)
    builder.setupNameTable({"familyName": family, "styleName": "Regular"})
    builder.setupPost()
    builder.save(str(path))
    return path


def bars_font(path: Path) -> Path:
    """'I' is a bar 2 x 10 cells at letter height 10 (advance 3): "II" is two such bars with
    one empty column between them, 5 cells wide."""
    return bar_font(path)
