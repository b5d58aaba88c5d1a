"""Words shaped by HarfBuzz: right to left, joined, ligatures; plain words as before.

The font is DejaVu Sans from Debian's fonts-dejavu-core (.ci/run installs it), which
covers Hebrew and Arabic and has Latin ligatures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from afterimage_video.grid import Geometry
from afterimage_video.shapes.target import TextTarget, target_grid
from afterimage_video.shapes.text.text import grid_font_path, layout_word, load_font, shaped_word

DEJAVU = Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
PAPER = Geometry(800, 600, 25)


def _names(word: str) -> list[str]:
    layout = layout_word(word, PAPER, DEJAVU, 8)
    assert [x for _, x in layout.glyphs] == sorted(x for _, x in layout.glyphs)  # left to right
    return [name for name, _ in layout.glyphs]


def _cmap(word: str) -> list[str]:
    cmap = load_font(DEJAVU).getBestCmap()
    return [cmap[ord(character)] for character in word]


def test_hebrew_runs_right_to_left() -> None:
    word = "שלום"
    # In visual order, left to right: the final mem first, shin last.
    assert _names(word) == _cmap(word)[::-1]
    assert _names(word)[0] == "uni05DD"


def test_arabic_letters_join_and_lam_alef_is_one_glyph() -> None:
    word = "سلام"
    # Left to right: meem (the last letter), lam-alef as one glyph (U+FEFC, its final form),
    # and seen (the first) in its initial form (U+FEB3), joined to what follows.
    assert _names(word) == ["uni0645", "uniFEFC", "uniFEB3"]
    assert _cmap(word) == ["uni0633", "uni0644", "uni0627", "uni0645"]  # the letters alone


def test_a_latin_ligature_is_drawn_as_the_font_draws_it() -> None:
    assert _names("office") == ["o", "uniFB03", "c", "e"]  # U+FB03: the ffi ligature


def test_plain_words_keep_the_layout_that_narrows_letters() -> None:
    assert shaped_word("hello", grid_font_path(), load_font(grid_font_path())) is None
    assert shaped_word("hello", DEJAVU, load_font(DEJAVU)) is None  # no ligature, no kerning
    assert layout_word("window", PAPER, grid_font_path(), 10).narrowed  # still narrowed


@pytest.mark.parametrize("word", ["שלום", "سلام", "office"])
def test_shaped_words_render(word: str) -> None:
    grid = target_grid(TextTarget(word, DEJAVU, letter_height=8, background=1), PAPER, 2)
    assert int(np.sum(grid == 2)) > 20
