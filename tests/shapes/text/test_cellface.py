"""The grid font's table of cells: made from the font, used only for it, and laying out and
drawing every word exactly as fontTools and FreeType do from the TTF."""

from __future__ import annotations

import shutil
import string
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from afterimage_video.errors import FitError, WordMisfitError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.text import cellface, fontbuild, text
from afterimage_video.shapes.text.cellface import CellFace, cell_face, table_path
from afterimage_video.shapes.text.text import (
    OutlineFace,
    grid_font_path,
    layout_coverage,
    layout_word,
)

PAPER = Geometry()  # 800 x 600, m = 25: 32 x 24 cells
CHARACTERS = string.ascii_letters + string.digits + " .,!?-':"


@pytest.fixture
def by_freetype(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    """Within the test, the grid font is read by fontTools and drawn by FreeType."""
    text.font_face.cache_clear()
    monkeypatch.setattr(text, "cell_face", lambda font: None)
    yield
    text.font_face.cache_clear()


def both_ways(
    word: str, geometry: Geometry, letter_height: float, offset: tuple[int, int] = (0, 0)
) -> tuple[object, object]:
    """(layout, coverage) from the table and from the TTF, or the error each raises."""
    results = []
    for use_table in (True, False):
        text.font_face.cache_clear()
        face = cell_face(grid_font_path()) if use_table else None
        original = text.cell_face
        text.cell_face = lambda font, face=face: face  # type: ignore[assignment]
        try:
            assert isinstance(text.font_face(grid_font_path()), CellFace) == use_table
            layout = layout_word(word, geometry, grid_font_path(), letter_height, offset)
            coverage = layout_coverage(layout, geometry, grid_font_path())
            results.append((layout, coverage.tobytes(), coverage.shape))
        except (FitError, WordMisfitError) as error:
            results.append((type(error), str(error)))
        finally:
            text.cell_face = original  # type: ignore[assignment]
            text.font_face.cache_clear()
    return results[0], results[1]


def test_the_shipped_table_is_made_from_the_shipped_font() -> None:
    font = grid_font_path()
    assert table_path(font).read_text(encoding="utf-8") == fontbuild.cell_table_text(
        font.read_bytes()
    )


def test_a_table_is_used_only_for_the_font_it_was_made_from(tmp_path: Path) -> None:
    font = tmp_path / "AfterimageGrid.ttf"
    shutil.copy(grid_font_path(), font)
    assert cell_face(font) is None  # no table beside it
    shutil.copy(table_path(grid_font_path()), table_path(font))
    assert isinstance(cell_face(font), CellFace)
    changed = tmp_path / "changed" / "AfterimageGrid.ttf"
    changed.parent.mkdir()
    changed.write_bytes(font.read_bytes() + b"\0")
    shutil.copy(table_path(font), table_path(changed))
    assert cell_face(changed) is None


def test_the_table_reads_every_glyph_as_fonttools_does(by_freetype: None) -> None:
    table = cell_face(grid_font_path())
    outline = text.font_face(grid_font_path())
    assert isinstance(table, CellFace) and isinstance(outline, OutlineFace)
    assert table.cap_height == outline.cap_height
    assert table.plain("hello") and outline.plain("hello")
    for code in range(0x250):
        assert table.glyph(chr(code)) == outline.glyph(chr(code)), hex(code)
    for name in outline.font.getGlyphOrder():
        assert table.has(name) and outline.has(name)
        assert table.advance(name) == outline.advance(name), name
        assert table.ink_box(name) == outline.ink_box(name), name
    assert not table.has("x.missing") and not outline.has("x.missing")


@pytest.mark.parametrize("letter_height", [10.0, 20.0, 30.0, 5.0, 12.5])
@pytest.mark.parametrize(
    "word", ["hello", "window", "summer", "WINDOW", "Hi 42!", "a-b", "O'k", "mammal"]
)
def test_words_lay_out_and_draw_as_freetype_draws_them(word: str, letter_height: float) -> None:
    # At 10, 20 and 30 cells a glyph cell spans whole grid cells and is stamped; at 5 and
    # 12.5 FreeType draws from the table's layout. Both must equal the TTF's way exactly.
    for geometry in (PAPER, Geometry(800, 600, 22), Geometry(1920, 1080, 10)):
        for offset in ((0, 0), (3, -2)):
            table, outline = both_ways(word, geometry, letter_height, offset)
            assert table == outline, (word, geometry, offset)


@settings(max_examples=40, deadline=None)
@given(
    word=st.text(alphabet=CHARACTERS, min_size=1, max_size=7),
    letter_height=st.sampled_from([10.0, 20.0, 7.0]),
    offset=st.tuples(st.integers(-4, 4), st.integers(-4, 4)),
)
def test_any_word_is_the_same_from_the_table_as_from_the_font(
    word: str, letter_height: float, offset: tuple[int, int]
) -> None:
    table, outline = both_ways(word, PAPER, letter_height, offset)
    assert table == outline


def test_a_stamp_off_whole_cells_falls_back_to_freetype() -> None:
    face = cell_face(grid_font_path())
    assert face is not None
    assert face.grid_cells_per_glyph_cell(0.01) == 1
    assert face.grid_cells_per_glyph_cell(0.02) == 2
    assert face.grid_cells_per_glyph_cell(0.005) is None  # half a grid cell
    assert face.grid_cells_per_glyph_cell(0.0125) is None
    # A glyph placed half a cell along cannot be stamped.
    origin = (0.0, 1000.0, 2, 2)
    assert cellface.stamped_coverage(face, (("H", 50.0),), origin, 1, (24, 32)) is None
    stamped = cellface.stamped_coverage(face, (("H", 0.0),), origin, 1, (24, 32))
    assert stamped is not None and stamped.sum() == sum(r.count("#") for r in face.glyphs["H"].rows)
    assert np.array_equal(np.flatnonzero(stamped.any(axis=1)), np.arange(2, 12))
