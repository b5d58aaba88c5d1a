"""A word whose strokes are thinner than a cell is told to be illegible, measured on the grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fontTools.fontBuilder import FontBuilder
from fontTools.pens.ttGlyphPen import TTGlyphPen
from shapes_helpers import SMALL

from afterimage_video.errors import ShapeError
from afterimage_video.shapes.target import TextTarget, target_layer
from afterimage_video.shapes.text.legibility import legibility_note


def bars_font(path: Path, stroke: int, a_stroke: int | None = None) -> Path:
    """A font whose letters a-z are two vertical bars `stroke` units wide (`a_stroke` for
    'a'), 500 high (the cap height), 400 apart; at letter height 5 a unit is 1/100 cell."""
    letters = [chr(c) for c in range(ord("a"), ord("z") + 1)]
    names = [".notdef", *letters]
    builder = FontBuilder(unitsPerEm=1000, isTTF=True)
    builder.setupGlyphOrder(names)
    builder.setupCharacterMap({ord(c): c for c in letters})
    glyphs = {}
    for name in names:
        pen = TTGlyphPen(None)
        width = a_stroke if name == "a" and a_stroke is not None else stroke
        if name != ".notdef":
            for left in (0, 400):
                pen.moveTo((left, 0))
                pen.lineTo((left, 500))
                pen.lineTo((left + width, 500))
                pen.lineTo((left + width, 0))
                pen.closePath()
        glyphs[name] = pen.glyph()
    builder.setupGlyf(glyphs)
    builder.setupHorizontalMetrics({name: (600, 0) for name in names})
    builder.setupHorizontalHeader(ascent=800, descent=-200)
    builder.setupNameTable({"familyName": "Bars", "styleName": "Regular"})
    builder.setupOS2(sCapHeight=500, sTypoAscender=800, usWinAscent=800)
    builder.setupPost()
    builder.save(str(path))
    return path


def test_hairline_strokes_lose_letters_and_are_told(tmp_path: Path) -> None:
    # b and c have strokes of 0.3 cells: no cell is covered half, so they vanish from the
    # grid, and only 'a' (strokes a cell wide) is left of "abc".
    font = bars_font(tmp_path / "thin.ttf", 30, a_stroke=100)
    layer = target_layer(TextTarget("abc", font, letter_height=5, background=1), SMALL, 2)
    assert int(layer.drawn.sum()) == 2 * 5
    assert layer.notes == (
        "text 'abc' may not be legible at letter height 5 in thin.ttf: 'b', 'c' draw no cell"
        " (its strokes are thinner than a cell); use a larger --letter-height or a bolder font",
    )


def test_a_word_gone_altogether_is_refused(tmp_path: Path) -> None:
    font = bars_font(tmp_path / "thin.ttf", 30)
    with pytest.raises(ShapeError, match=r"text 'ab' covers no cell at this square size"):
        target_layer(TextTarget("ab", font, letter_height=5, background=1), SMALL, 2)


def test_strokes_a_cell_thick_draw_every_letter_and_say_nothing(tmp_path: Path) -> None:
    font = bars_font(tmp_path / "bold.ttf", 100)
    layer = target_layer(TextTarget("ab", font, letter_height=5, background=1), SMALL, 2)
    assert layer.notes == ()
    assert int(layer.drawn.sum()) == 4 * 5  # four bars, each one cell wide and 5 high


@pytest.mark.parametrize("word", ["hello", "window"])
def test_the_grid_font_words_are_legible(word: str) -> None:
    layer = target_layer(TextTarget(word), SMALL.__class__(800, 600, 25), 2)
    assert not any("legible" in note for note in layer.notes)


def test_a_word_that_keeps_its_letters_but_loses_half_its_ink_is_told() -> None:
    coverage = np.full((5, 10), 0.4)
    drawn = np.zeros((5, 10), dtype=bool)
    drawn[0, :4] = True  # 4 cells drawn for 20 cells' worth of ink
    note = legibility_note("ab", 5, "f.ttf", coverage, drawn, [])
    assert note == (
        "text 'ab' may not be legible at letter height 5 in f.ttf: 4 cells are drawn for 20.0"
        " cells' worth of ink (its strokes are thinner than a cell); use a larger"
        " --letter-height or a bolder font"
    )
    drawn[:, :] = True
    assert legibility_note("ab", 5, "f.ttf", coverage, drawn, []) is None
