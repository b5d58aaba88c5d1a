"""The Afterimage Grid font: its build, its metric grid, its strokes and its legibility."""

from __future__ import annotations

import io
import itertools
import os
import shutil
import string
import subprocess
import sys
from fractions import Fraction
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from fontTools.pens.freetypePen import FreeTypePen
from fontTools.pens.recordingPen import RecordingPen
from fontTools.pens.transformPen import TransformPen
from fontTools.ttLib import TTFont
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray
from PIL import Image, ImageFilter

from afterimage_video.errors import GlyphSourceError, InputError, WordMisfitError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.text import fontbuild
from afterimage_video.shapes.text.fontbuild import CELL, ROWS, ROWS_BELOW
from afterimage_video.shapes.text.text import (
    DEFAULT_LETTER_HEIGHT,
    NARROWING_ORDER,
    grid_font_path,
    layout_word,
)

REQUIRED = string.ascii_lowercase + string.ascii_uppercase + string.digits
PUNCTUATION = " .,!?-':"
PAPER_WORDS = ["hello", "world", "red", "low", "light"]
GRID_COLUMNS, GRID_ROWS = 32, 24  # 800 x 600 px at m = 25

Bitmap = NDArray[np.float64]


@cache
def source_text() -> str:
    return (resources.files("afterimage_video.fonts") / fontbuild.SOURCE_NAME).read_text("utf-8")


@cache
def committed_font_bytes() -> bytes:
    return (resources.files("afterimage_video.fonts") / fontbuild.FONT_NAME).read_bytes()


@cache
def font() -> TTFont:
    return TTFont(io.BytesIO(committed_font_bytes()))


@cache
def glyphs() -> dict[str, fontbuild.GlyphSource]:
    return fontbuild.parse_glyph_source(source_text())


# Source keys ('n narrow') and the characters of the narrow alternates.
NARROW = [key for key, glyph in glyphs().items() if glyph.variant == fontbuild.NARROW]
NARROW_CHARS = "".join(glyphs()[key].char for key in NARROW)


def source_bitmap(key: str) -> Bitmap:
    rows = glyphs()[key].rows
    return np.array([[cell == fontbuild.INK for cell in row] for row in rows], dtype=np.float64)


def names_of(text: str) -> list[str]:
    cmap = font().getBestCmap()
    return [cmap[ord(c)] for c in text]


def word_width_cells(text: str | list[str]) -> int:
    """Width of the ink of a word (or glyph names) in cells: the advances less the last spacing."""
    names = names_of(text) if isinstance(text, str) else text
    hmtx = font()["hmtx"]
    advances: int = sum(hmtx[name][0] for name in names)
    return advances // CELL - 1


def render(text: str | list[str], px_per_cell: int) -> Bitmap:
    """Coverage of `text` (or glyph names) drawn with FreeType from the TTF, 13 cell rows tall."""
    tt = font()
    names = names_of(text) if isinstance(text, str) else text
    glyph_set, hmtx = tt.getGlyphSet(), tt["hmtx"]
    pen = FreeTypePen(glyph_set)
    x = 0
    for name in names:
        glyph_set[name].draw(TransformPen(pen, (1, 0, 0, 1, x, 0)))
        x += hmtx[name][0]
    scale = px_per_cell / CELL
    width = word_width_cells(names) * px_per_cell
    transform = (scale, 0, 0, scale, 0, ROWS_BELOW * px_per_cell)
    coverage: Bitmap = pen.array(width=width, height=ROWS * px_per_cell, transform=transform)
    return coverage


def ink_rows(bitmap: Bitmap) -> int:
    rows = np.flatnonzero(bitmap.any(axis=1))
    return int(rows[-1] - rows[0] + 1)


# --- build -------------------------------------------------------------------


def test_committed_font_equals_a_fresh_build() -> None:
    assert fontbuild.build_font(source_text()) == committed_font_bytes(), (
        "fonts/AfterimageGrid.ttf is stale: run python -m afterimage_video.shapes.text.fontbuild"
    )


def test_build_is_deterministic() -> None:
    assert fontbuild.build_font(source_text()) == fontbuild.build_font(source_text())
    head = font()["head"]
    assert head.created == head.modified == fontbuild.TIMESTAMP


def test_command_line_build_matches_in_another_time_zone(tmp_path: Path) -> None:
    out = tmp_path / "grid.ttf"
    env = {**os.environ, "TZ": "Pacific/Kiritimati", "PYTHONHASHSEED": "12345"}
    command = [sys.executable, "-m", "afterimage_video.shapes.text.fontbuild", "--output", str(out)]
    subprocess.run(command, check=True, env=env, capture_output=True)
    assert out.read_bytes() == committed_font_bytes()


def test_command_line_reports_a_bad_source(tmp_path: Path) -> None:
    bad = tmp_path / "bad.txt"
    bad.write_text("char a\n#x#\n", encoding="utf-8")
    out = tmp_path / "never.ttf"
    command = [sys.executable, "-m", "afterimage_video.shapes.text.fontbuild", "--source", str(bad)]
    result = subprocess.run([*command, "--output", str(out)], capture_output=True, text=True)
    assert result.returncode == 2
    assert "line 2" in result.stderr.splitlines()[-1]
    assert not out.exists()


def test_names_and_vertical_metrics() -> None:
    tt = font()
    assert tt["name"].getDebugName(1) == "Afterimage Grid"
    os2, hhea = tt["OS/2"], tt["hhea"]
    assert os2.sCapHeight == 1000
    assert os2.sxHeight == 700
    assert (hhea.ascent, hhea.descent) == (1000, -300)
    assert (os2.sTypoAscender, os2.sTypoDescender) == (1000, -300)
    assert (os2.usWinAscent, os2.usWinDescent) == (1000, 300)


def test_glyph_heights_agree_with_the_declared_metrics() -> None:
    glyf = font()["glyf"]
    for name in ("H", "E", "T", "b", "d", "h", "k", "l"):
        assert glyf[name].yMax == 1000, name
    for name in ("x", "z", "o", "n", "u", "v", "w"):
        assert (glyf[name].yMin, glyf[name].yMax) == (0, 700), name
    for name in ("g", "j", "p", "q", "y"):
        assert glyf[name].yMin == -300, name


# --- the metric grid -----------------------------------------------------------


def test_cmap_covers_letters_digits_and_punctuation() -> None:
    cmap = font().getBestCmap()
    missing = [c for c in REQUIRED + PUNCTUATION if ord(c) not in cmap]
    assert missing == []


@pytest.mark.parametrize("char", list(REQUIRED + PUNCTUATION))
def test_outline_lies_on_the_100_unit_grid(char: str) -> None:
    tt = font()
    name = tt.getBestCmap()[ord(char)]
    recording = RecordingPen()
    tt.getGlyphSet()[name].draw(recording)
    points = [point for _, args in recording.value for point in args]
    assert all(x % CELL == 0 and y % CELL == 0 for x, y in points)
    assert all(op in ("moveTo", "lineTo", "closePath") for op, _ in recording.value)


@pytest.mark.parametrize("char", list(REQUIRED + PUNCTUATION))
def test_advance_is_ink_width_plus_one_cell(char: str) -> None:
    tt = font()
    name = tt.getBestCmap()[ord(char)]
    advance, lsb = tt["hmtx"][name]
    glyph = tt["glyf"][name]
    assert lsb == 0
    if glyph.numberOfContours:
        assert glyph.xMin == 0
        assert advance == glyph.xMax + CELL
    assert advance == (glyphs()[char].columns + 1) * CELL


@pytest.mark.parametrize("char", list(REQUIRED + PUNCTUATION))
def test_rendering_at_one_pixel_per_cell_gives_the_source_bitmap(char: str) -> None:
    # Any seam between neighbouring cells or a wrongly wound contour would
    # leave a pixel below full coverage.
    expected = source_bitmap(char)
    actual = render(char, 1) if char != " " else np.zeros_like(expected)
    np.testing.assert_array_equal(actual, expected)


def test_a_word_renders_as_its_glyphs_with_one_empty_column_between() -> None:
    pieces = [source_bitmap("l"), np.zeros((ROWS, 1)), source_bitmap("o")]
    np.testing.assert_array_equal(render("lo", 1), np.hstack(pieces))


# --- narrow alternates ----------------------------------------------------------


def narrow_name(key: str) -> str:
    return glyphs()[key].name


def test_every_letter_and_digit_wider_than_4_cells_has_a_narrower_alternate() -> None:
    wide = [c for c in REQUIRED if glyphs()[c].columns > 4]
    assert [c for c in wide if f"{c} narrow" not in glyphs()] == []
    for key in NARROW:
        assert glyphs()[key].columns < glyphs()[glyphs()[key].char].columns, key
    # Lowercase and digits lose one column, m and w two; capitals go to 4, 5 or 6 columns.
    widths = {glyphs()[key].char: glyphs()[key].columns for key in NARROW}
    small = [c for c in wide if c in string.ascii_lowercase + string.digits and c not in "mw"]
    assert all(widths[c] == glyphs()[c].columns - 1 for c in small)
    assert (widths["m"], widths["w"], widths["r"]) == (6, 6, 3)
    assert all(widths[c] <= 6 for c in wide if c in string.ascii_uppercase)


def test_narrow_alternates_are_unencoded_glyphs_after_the_encoded_ones() -> None:
    order = font().getGlyphOrder()
    names = [narrow_name(key) for key in NARROW]
    assert all(name.endswith(".narrow") for name in names)
    assert set(names) <= set(order)
    assert not set(names) & set(font().getBestCmap().values())
    first = min(order.index(name) for name in names)
    assert first == len(font().getBestCmap()) + 1  # after .notdef and every encoded glyph


@pytest.mark.parametrize("key", NARROW)
def test_narrow_glyph_renders_as_its_source_bitmap_on_the_grid(key: str) -> None:
    name = narrow_name(key)
    advance, lsb = font()["hmtx"][name]
    assert (advance, lsb) == ((glyphs()[key].columns + 1) * CELL, 0)
    np.testing.assert_array_equal(render([name], 1), source_bitmap(key))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.booleans(), min_size=6, max_size=6), min_size=ROWS, max_size=ROWS))
def test_any_cell_pattern_renders_exactly_as_drawn(cells: list[list[bool]]) -> None:
    # Random patterns are full of cells that touch only at a corner and of
    # holes, the cases where a union of squares most easily gets a seam.
    bitmap = np.array(cells, dtype=np.float64)
    columns = np.flatnonzero(bitmap.any(axis=0))
    if columns.size == 0:
        return
    bitmap = bitmap[:, columns[0] : columns[-1] + 1]
    rows = ["".join("#" if ink else "." for ink in row) for row in bitmap]
    tt = TTFont(io.BytesIO(fontbuild.build_font("\n".join(["char a", *rows]))))
    pen = FreeTypePen(tt.getGlyphSet())
    tt.getGlyphSet()["a"].draw(pen)
    transform = (1 / CELL, 0, 0, 1 / CELL, 0, ROWS_BELOW)
    coverage = pen.array(width=bitmap.shape[1], height=ROWS, transform=transform)
    np.testing.assert_array_equal(coverage, bitmap)


# --- design ----------------------------------------------------------------------


def thick_fraction(bitmap: Bitmap) -> float:
    """Fraction of ink cells in horizontal runs of 2 or more cells."""
    thick = 0
    for row in bitmap.astype(bool):
        runs = [len(list(group)) for ink, group in itertools.groupby(row) if ink]
        thick += sum(run for run in runs if run >= 2)
    return thick / int(bitmap.sum())


@pytest.mark.parametrize("char", list(REQUIRED + PUNCTUATION.strip()))
def test_strokes_are_mostly_two_cells_thick(char: str) -> None:
    # Section 3.1 of the paper: lines one cell thick became unreadable in the afterimage.
    bitmap = render(char, 1)
    assert thick_fraction(bitmap) >= 0.8, "horizontal runs"
    assert thick_fraction(bitmap.T) >= 0.8, "vertical runs"


def glyph_thickness(key: str) -> Fraction:
    """The smaller of the thick fractions across and down: how much of the ink is 2 thick."""
    bitmap = source_bitmap(key)
    return min(Fraction(thick_fraction(bitmap)), Fraction(thick_fraction(bitmap.T)))


@pytest.mark.parametrize("key", NARROW)
def test_narrow_strokes_are_still_mostly_two_cells_thick(key: str) -> None:
    # A narrow glyph gives up a column by making one stroke 1 cell thick (m and
    # w: two short sides), so the regular bound of 0.8 is too strict for it; a
    # letter of two 2-cell strokes with one of them thinned keeps about 3/4 of
    # its ink in 2-cell runs, and at least half must be, in both directions, for
    # the strokes to be "mostly two square units thick" (Section 3.1).
    assert glyph_thickness(key) >= Fraction(1, 2)


def test_most_narrow_glyphs_keep_the_regular_thickness() -> None:
    regular = [key for key in NARROW if glyph_thickness(key) >= Fraction(4, 5)]
    assert len(regular) >= 3 * len(NARROW) // 4


def test_the_narrowing_order_ranks_the_alternates_by_their_thick_strokes() -> None:
    # text.NARROWING_ORDER is written out by hand; it must follow the glyphs.
    ranked = sorted(NARROW, key=lambda key: (-glyph_thickness(key), glyphs()[key].char))
    assert "".join(glyphs()[key].char for key in ranked) == NARROWING_ORDER


def test_most_letters_are_compact() -> None:
    widths = {c: glyphs()[c].columns for c in string.ascii_lowercase}
    assert (widths["i"], widths["l"]) == (2, 2)
    assert all(widths[c] <= 4 for c in "tjcr")
    assert all(widths[c] <= 8 for c in "mw")
    assert sum(w == 5 for w in widths.values()) >= 15


@pytest.mark.parametrize("word", [*PAPER_WORDS, "yellow", "planet", "eye", "moon", "shape"])
def test_short_words_fit_the_papers_grid(word: str) -> None:
    bitmap = render(word, 1)
    assert word_width_cells(word) == bitmap.shape[1] <= GRID_COLUMNS
    assert ink_rows(bitmap) <= GRID_ROWS
    assert bitmap[:, 0].any() and bitmap[:, -1].any()


def test_word_widths_in_cells() -> None:
    widths = {word: word_width_cells(word) for word in PAPER_WORDS}
    assert widths == {"hello": 23, "world": 28, "red": 16, "low": 17, "light": 22}


def cell_distance(a: str, b: str) -> int:
    """Cells in which two strings' bitmaps differ, left-aligned on the baseline."""
    first, second = render(a, 1), render(b, 1)
    width = max(first.shape[1], second.shape[1])
    first = np.pad(first, ((0, 0), (0, width - first.shape[1])))
    second = np.pad(second, ((0, 0), (0, width - second.shape[1])))
    return int((first != second).sum())


def glyph_distance(a: str, b: str) -> int:
    """Cells in which two glyphs (source keys such as 'n' or 'n narrow') differ, left-aligned."""
    first, second = source_bitmap(a), source_bitmap(b)
    width = max(first.shape[1], second.shape[1])
    first = np.pad(first, ((0, 0), (0, width - first.shape[1])))
    second = np.pad(second, ((0, 0), (0, width - second.shape[1])))
    return int((first != second).sum())


@pytest.mark.slow
def test_every_glyph_is_different() -> None:
    chars = [c for c in REQUIRED + PUNCTUATION.strip()]
    same = [(a, b) for a, b in itertools.combinations(chars, 2) if cell_distance(a, b) == 0]
    assert same == []


@pytest.mark.slow
def test_every_narrow_glyph_differs_from_every_other_glyph_in_3_cells() -> None:
    keys = [key for key in glyphs() if key != " "]
    close = [
        (a, b, glyph_distance(a, b))
        for a, b in itertools.product(NARROW, keys)
        if glyphs()[a].char != glyphs()[b].char and glyph_distance(a, b) < 3
    ]
    assert close == []


@pytest.mark.parametrize(
    ("a", "b"),
    [
        *[("o", "a"), ("o", "e"), ("a", "e"), ("n", "h"), ("i", "l"), ("l", "1"), ("i", "1")],
        *[("I", "l"), ("0", "O"), ("5", "S"), ("2", "Z"), ("rn", "m"), ("0", "o"), ("8", "B")],
    ],
)
def test_easily_confused_glyphs_differ(a: str, b: str) -> None:
    assert cell_distance(a, b) >= 2


@pytest.mark.parametrize(
    ("a", "b"),
    [
        *[("O narrow", "0"), ("O narrow", "0 narrow"), ("D narrow", "0"), ("D narrow", "O narrow")],
        *[("n narrow", "u narrow"), ("n narrow", "h narrow"), ("M narrow", "N narrow")],
        *[("T narrow", "I"), ("L narrow", "l"), ("S narrow", "5 narrow"), ("Z narrow", "2 narrow")],
        *[("B narrow", "8 narrow"), ("B narrow", "D narrow"), ("8 narrow", "S narrow")],
    ],
)
def test_narrow_look_alikes_differ(a: str, b: str) -> None:
    assert glyph_distance(a, b) >= 4


# --- legibility by OCR -------------------------------------------------------------

# Each word is rendered from the TTF in its whole line box (cap height to
# descender, so that tesseract sees where the baseline and x-height lie), a
# cell becoming 8 x 8 px, black on white with a 2-cell margin and a slight
# blur that softens the staircase edges. --psm 13 reads the image as one raw
# line; --psm 8 skips some words because page layout analysis finds no text.
# Reads stay exact from 7 to 12 px per cell and blur 0.2 to 0.35 cells.
OCR_CELL_PX = 8
OCR_MARGIN_CELLS = 2
OCR_BLUR_PX = 2.4
OCR_WORDS = [
    *PAPER_WORDS,
    *["yellow", "planet", "afterimage", "the", "quick", "brown", "fox", "jumps"],
    *["over", "lazy", "dog", "HELLO", "WORLD", "RED", "LOW", "LIGHT", "QUICK", "BROWN"],
    *["FOX", "JUMPS", "OVER", "LAZY", "DOG"],
    *["Hello", "World", "hello!", "what?", "it's", "well-lit", "red.", "yes,", "note:"],
    *["0123456789", "2024"],
]
# Words the text layout narrows to fit the paper's 32 columns; their glyphs
# are those it picks (tests/test_narrow_words.py checks the picking).
NARROWED_OCR_WORDS = [
    *["window", "summer", "number", "always", "before", "orange", "garden", "second"],
    *["across", "winter", "muffin", "rhythm", "monday", "medium", "market", "hammer"],
    *["WORLD", "WATER", "MONEY", "WOMAN", "BROWN", "OCEAN", "DREAM", "KNOWN"],
    *["FRIEND", "SCHOOL", "FLOWER", "PEOPLE", "SILVER", "PURPLE", "BRIDGE", "202458"],
]


def tesseract() -> str:
    found = shutil.which("tesseract")
    if found is None:
        pytest.fail("tesseract is not installed; install it with: apt-get install tesseract-ocr")
    return found


def paper_glyphs(word: str) -> list[str]:
    """The glyphs the text layout draws the word in at 32 x 24 cells; regular if it does not fit."""
    try:
        layout = layout_word(word, Geometry(), grid_font_path(), DEFAULT_LETTER_HEIGHT)
    except WordMisfitError:
        return names_of(word)
    return [name for name, _ in layout.glyphs]


def ocr_image(word: str) -> Image.Image:
    coverage = render(paper_glyphs(word), OCR_CELL_PX)
    margin = OCR_MARGIN_CELLS * OCR_CELL_PX
    padded = np.pad(coverage, margin)
    grey = np.round(255 * (1 - padded)).astype(np.uint8)
    return Image.fromarray(grey).filter(ImageFilter.GaussianBlur(OCR_BLUR_PX))


def read_words(images: list[Image.Image], workdir: Path) -> list[str]:
    """What tesseract reads in each image, each a page of one run (its model loaded once,
    not once an image): a list of the images' files as its input, the pages' text parted
    by form feeds."""
    paths = []
    for index, image in enumerate(images):
        paths.append(workdir / f"word-{index}.png")
        image.save(paths[-1])
    listing = workdir / "words.txt"
    listing.write_text("".join(f"{path}\n" for path in paths), encoding="utf-8")
    command = [tesseract(), str(listing), "stdout", "--psm", "13"]
    env = {**os.environ, "OMP_THREAD_LIMIT": "1"}
    result = subprocess.run(command, capture_output=True, text=True, check=True, env=env)
    pages = result.stdout.split("\f")
    assert len(pages) in (len(images), len(images) + 1), result.stdout  # a last form feed
    return [page.strip() for page in pages[: len(images)]]


@pytest.fixture(scope="module")
def tesseract_reads(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    words = OCR_WORDS + NARROWED_OCR_WORDS
    reads = read_words([ocr_image(word) for word in words], tmp_path_factory.mktemp("ocr"))
    return dict(zip(words, reads, strict=True))


@pytest.mark.slow
@pytest.mark.parametrize("word", OCR_WORDS + NARROWED_OCR_WORDS)
def test_tesseract_reads_the_word(word: str, tesseract_reads: dict[str, str]) -> None:
    assert tesseract_reads[word] == word


@pytest.mark.parametrize("word", NARROWED_OCR_WORDS)
def test_the_narrowed_words_are_drawn_narrow(word: str) -> None:
    glyphs = paper_glyphs(word)
    assert any(name.endswith(".narrow") for name in glyphs)
    assert word_width_cells(glyphs) <= GRID_COLUMNS < word_width_cells(word)


# --- errors in the glyph source -------------------------------------------------------


def glyph_block(char: str, rows: list[str]) -> str:
    return "\n".join([f"char {char}", *rows])


BLANK_ROWS = ["..."] * (ROWS - 1)
GOOD = glyph_block("a", ["###", *BLANK_ROWS])
NARROW_A = glyph_block("a narrow", ["##", *["..."[:2]] * (ROWS - 1)])


@pytest.mark.parametrize(
    ("text", "line", "words"),
    [
        (GOOD.replace("###", "#x#"), 2, "unknown cell character 'x'"),
        (GOOD + "\n" + glyph_block("a", ["###", *BLANK_ROWS]), 15, "duplicate glyph 'a'"),
        ("; comment\n\n" + glyph_block("b", ["###", "#.", *BLANK_ROWS[1:]]), 5, "has 2 cells"),
        (glyph_block("b", ["###", "##", *BLANK_ROWS[1:]]), 3, "has 2 cells"),
        (glyph_block("b", ["###", *BLANK_ROWS[1:]]), 1, "has 12 rows"),
        (glyph_block("bb", ["###", *BLANK_ROWS]), 1, "expected a header"),
        ("###\n" + GOOD, 1, "before the first"),
        (glyph_block("c", ["##.", *BLANK_ROWS]), 1, "empty first or last column"),
        (glyph_block("a wide", ["###", *BLANK_ROWS]), 1, "or 'char X narrow'"),
        (glyph_block("a narrow", ["###", *BLANK_ROWS]), 1, "no glyph 'a' to stand for"),
        (GOOD + "\n" + glyph_block("a narrow", ["###", *BLANK_ROWS]), 15, "not narrower"),
        (GOOD + "\n" + NARROW_A + "\n" + NARROW_A, 29, "duplicate glyph 'a narrow'"),
        (GOOD + "\n" + glyph_block("a narrow", ["##", *BLANK_ROWS]), 17, "'a narrow' has 3"),
    ],
)
def test_source_errors_name_the_line(text: str, line: int, words: str) -> None:
    with pytest.raises(GlyphSourceError) as caught:
        fontbuild.parse_glyph_source(text)
    assert isinstance(caught.value, InputError)
    message = str(caught.value)
    assert message.startswith(f"line {line}: ")
    assert words in message


def test_a_valid_source_parses() -> None:
    parsed = fontbuild.parse_glyph_source("; one glyph\n\n" + GOOD + "\n")
    assert list(parsed) == ["a"]
    assert parsed["a"].line == 3
    assert parsed["a"].advance == 400


def test_a_narrow_alternate_parses_and_builds_as_an_unencoded_glyph() -> None:
    parsed = fontbuild.parse_glyph_source(GOOD + "\n" + NARROW_A)
    assert list(parsed) == ["a", "a narrow"]
    narrow = parsed["a narrow"]
    assert (narrow.char, narrow.variant, narrow.name, narrow.advance) == (
        "a",
        "narrow",
        "a.narrow",
        300,
    )
    tt = TTFont(io.BytesIO(fontbuild.build_font(GOOD + "\n" + NARROW_A)))
    assert tt.getGlyphOrder() == [".notdef", "a", "a.narrow"]
    assert tt.getBestCmap() == {ord("a"): "a"}
    assert tt["hmtx"]["a.narrow"] == (300, 0)
