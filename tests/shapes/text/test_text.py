"""Words on the grid with the grid font: centred on the crosshair, exact cells, misfit errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fontTools.ttLib import TTFont

from afterimage_video.errors import FitError, FontError
from afterimage_video.grid import Geometry
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.shapes.target import TextTarget, target_grid
from afterimage_video.shapes.text import text
from afterimage_video.shapes.text.fontbuild import parse_glyph_source
from afterimage_video.shapes.text.text import grid_font_path, word_coverage

PAPER = Geometry(800, 600, 25)


def glyph_cells(word: str) -> np.ndarray:
    """The word spelled out from the glyph source, one glyph cell per grid cell, 1 cell apart."""
    source = parse_glyph_source((grid_font_path().parent / "afterimage-grid.txt").read_text())
    pieces = []
    for char in word:
        rows = np.array([[c == "#" for c in row] for row in source[char].rows], dtype=bool)
        pieces += [rows, np.zeros((rows.shape[0], 1), dtype=bool)]
    spelled = np.hstack(pieces[:-1])
    inked_rows = np.flatnonzero(spelled.any(axis=1))
    return spelled[inked_rows[0] : inked_rows[-1] + 1]


@pytest.mark.parametrize("word", ["hello", "world", "red", "low", "light"])
def test_grid_font_lands_one_glyph_cell_on_one_grid_cell(word: str) -> None:
    coverage = word_coverage(word, PAPER)
    assert set(np.unique(coverage)) <= {0.0, 1.0}
    rows, columns = np.nonzero(coverage)
    ink = coverage[rows.min() : rows.max() + 1, columns.min() : columns.max() + 1] == 1
    assert np.array_equal(ink, glyph_cells(word))


@pytest.mark.parametrize("word", ["hello", "red", "yellow", "quiz"])
def test_word_is_centred_on_the_crosshair(word: str) -> None:
    # The crosshair is the corner between columns 15 and 16 and rows 11 and 12.
    grid = target_grid(TextTarget(word), PAPER, 2)
    rows, columns = np.nonzero(grid == 2)
    left, right = columns.min(), PAPER.columns - 1 - columns.max()
    top, bottom = rows.min(), PAPER.rows - 1 - rows.max()
    assert abs(left - right) <= 1
    assert abs(top - bottom) <= 1


def test_word_is_at_the_top_level_on_a_background_at_a1() -> None:
    grid = target_grid(TextTarget("red"), PAPER, 3)
    assert set(np.unique(grid)) == {1, 3}


def test_a_word_that_does_not_fit_says_how_many_cells_it_needs_and_has() -> None:
    with pytest.raises(FitError) as raised:
        target_grid(TextTarget("afterimage"), PAPER, 2)
    message = str(raised.value)
    # Counted with every letter narrow: 57 columns in regular letters.
    assert "'afterimage' needs 48 x 13 cells" in message and "even with narrow letters" in message
    assert "the grid has 32 x 24" in message


def test_a_smaller_square_makes_room() -> None:
    grid = target_grid(TextTarget("afterimage"), Geometry(800, 600, 13), 2)
    assert grid.shape == (48, 62)  # ceil(300 / 13) = 24 rows and ceil(400 / 13) = 31 columns a side
    assert np.count_nonzero(grid == 2) == np.count_nonzero(glyph_cells("afterimage"))


def test_letter_height_scales_the_word() -> None:
    natural = np.count_nonzero(target_grid(TextTarget("low"), PAPER, 2) == 2)
    small = np.count_nonzero(target_grid(TextTarget("low", letter_height=5), PAPER, 2) == 2)
    assert small < natural / 2


def test_a_missing_glyph_is_named() -> None:
    with pytest.raises(FontError, match="no glyph for '€'"):
        word_coverage("5€", PAPER)


def test_an_unreadable_font_is_named(tmp_path: Path) -> None:
    bad = tmp_path / "bad.ttf"
    bad.write_bytes(b"not a font")
    not_a_font = r"bad\.ttf: not a font file \(TTF, OTF, WOFF, WOFF2, TTC\)$"
    with pytest.raises(FontError, match=not_a_font):
        word_coverage("hi", PAPER, bad)


def test_any_truetype_font_can_be_given(tmp_path: Path) -> None:
    # The grid font saved under another name stands in for "any TTF": same cells.
    copy = tmp_path / "copy.ttf"
    TTFont(str(grid_font_path())).save(str(copy))
    assert np.array_equal(word_coverage("low", PAPER, copy), word_coverage("low", PAPER))


def test_hello_f6_shows_the_word_in_the_target_but_not_in_the_bias() -> None:
    # f6 is bias-ambiguous: each level takes bias 0 or 1 at random, so the share of white
    # bias cells is the same inside the word and outside it.
    rendered = render(RenderSettings((TextTarget("hello"),), BUILTIN_RULE_SETS["f6"], seed=7))
    word = rendered.targets[0] == 2
    white = rendered.bias == 1
    assert 0.35 < white[word].mean() < 0.65
    assert 0.4 < white[~word].mean() < 0.6
    assert set(np.unique(rendered.target_images[0])) == {0, 255}
    assert len(np.unique(rendered.bias_image[:, :, 0])) == 2  # black, white; green is channel 1


@pytest.mark.slow
def test_hello_f6_stills_are_byte_identical_for_the_same_seed(run_cli, tmp_path: Path) -> None:
    for name in ("one", "two", "other"):
        seed = "8" if name == "other" else "7"
        status, _, err = run_cli(
            "render",
            "--text",
            "hello",
            "--rules",
            "f6",
            "--seed",
            seed,
            "--stills",
            tmp_path / name,
        )
        assert status == 0, err
    for still in ("bias.png", "trigger-1.png", "target-1.png"):
        assert (tmp_path / "one" / still).read_bytes() == (tmp_path / "two" / still).read_bytes()
    assert (tmp_path / "one" / "bias.png").read_bytes() != (
        tmp_path / "other" / "bias.png"
    ).read_bytes()


def test_trigger_of_f6_holds_four_greys_at_cell_centres() -> None:
    rendered = render(RenderSettings((TextTarget("hello"),), BUILTIN_RULE_SETS["f6"], seed=7))
    centres = rendered.trigger_images[0][12::25, 12::25, 0]
    assert set(np.unique(centres)) == {64, 122, 133, 189}  # 0.25, 0.48, 0.52, 0.74 x 255


def test_f3_words_default_to_a3_on_an_a2_background_of_random_greys() -> None:
    # With a2 as background, both the bias and the trigger around the word are random
    # (f3's a2 pairs are (0, .37) and (1, .63)), so the word is not a lone solid shape
    # on a solid ground.
    rendered = render(RenderSettings((TextTarget("light"),), BUILTIN_RULE_SETS["f3"], seed=13))
    target = rendered.targets[0]
    assert set(np.unique(target)) == {2, 3}
    background = target == 2
    assert 0.4 < (rendered.bias[background] == 1).mean() < 0.6
    assert 0.4 < (rendered.triggers[0][background] == 0.63).mean() < 0.6
    assert np.all(rendered.bias[~background] == 0)  # a3 = f3(0, 0.63): the risk the paper names


def test_a_font_file_is_read_within_a_limit(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # fontTools would read all of a large file into memory; it is refused instead.
    monkeypatch.setattr(text, "MAX_FONT_BYTES", 1000)
    large = tmp_path / "large.ttf"
    large.write_bytes(bytes(1001))
    with pytest.raises(FontError, match=r"large.ttf: larger than 1,000 bytes, the limit for font"):
        text.load_font(large)
    with pytest.raises(FontError, match=r": is a folder; give the font file itself$"):
        text.load_font(tmp_path)
    # A real font within the limit still loads.
    monkeypatch.setattr(text, "MAX_FONT_BYTES", grid_font_path().stat().st_size)
    text.load_font.cache_clear()
    assert "glyf" in text.load_font(grid_font_path())
