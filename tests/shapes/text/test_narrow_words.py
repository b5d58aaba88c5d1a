"""Words too wide for the grid in regular glyphs: narrow alternates, as few as make them fit."""

from __future__ import annotations

import itertools
import time
from pathlib import Path

import numpy as np
import pytest

from afterimage_video.errors import FitError, WordMisfitError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import NO_OFFSET
from afterimage_video.shapes.text import fontbuild
from afterimage_video.shapes.text.text import (
    DEFAULT_LETTER_HEIGHT,
    NARROW_SUFFIX,
    Layout,
    fewest_narrow,
    grid_font_path,
    layout_word,
    load_font,
    word_coverage,
)

PAPER = Geometry(800, 600, 25)  # 32 x 24 cells
SIX_LETTER_WORDS = [
    *["window", "summer", "number", "always", "before", "orange", "garden", "second"],
    *["across", "winter", "muffin", "rhythm", "mother", "father", "friend", "family"],
    *["school", "flower", "animal", "people", "listen", "dinner", "bottle", "button"],
    *["market", "nature", "doctor", "basket", "pocket", "forest", "island", "bridge"],
    *["silver", "golden", "purple", "sunday", "monday", "wonder", "medium", "hammer"],
]
FIVE_LETTER_CAPITALS = [
    *["WORLD", "WATER", "HELLO", "MONEY", "WOMAN", "HOUSE", "MUSIC", "NIGHT", "QUEEN"],
    *["SMILE", "HAPPY", "GREEN", "BLACK", "WHITE", "BROWN", "MAGIC", "OCEAN", "DREAM"],
    *["KNOWN", "ZEBRA"],
]
SIX_LETTER_CAPITALS = ["FRIEND", "SCHOOL", "FLOWER", "PEOPLE", "SILVER", "PURPLE", "BRIDGE"]
# Too wide even narrow: two of m/w among wide letters, most 6-letter capitals with N, O, D.
STILL_TOO_WIDE = {"mammal": 33, "wombat": 33, "WINDOW": 37, "ORANGE": 34, "WINTER": 33}


def paper_layout(word: str, font: Path | None = None) -> Layout:
    path = grid_font_path() if font is None else font
    return layout_word(word, PAPER, path, DEFAULT_LETTER_HEIGHT)


def ink_columns(word: str, font: Path | None = None) -> int:
    columns = np.flatnonzero(word_coverage(word, PAPER, font).any(axis=0))
    return int(columns[-1] - columns[0] + 1)


@pytest.fixture(scope="module")
def plain_font(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The grid font built without its narrow alternates."""
    source = (grid_font_path().parent / fontbuild.SOURCE_NAME).read_text(encoding="utf-8")
    kept, skipping = [], False
    for line in source.splitlines():
        if line.startswith(fontbuild.HEADER):
            skipping = line.endswith(" " + fontbuild.NARROW)
        if not skipping:
            kept.append(line)
    path = tmp_path_factory.mktemp("plain") / "plain.ttf"
    path.write_bytes(fontbuild.build_font("\n".join(kept)))
    return path


@pytest.mark.parametrize("word", SIX_LETTER_WORDS + FIVE_LETTER_CAPITALS + SIX_LETTER_CAPITALS)
def test_the_word_fits_the_papers_32_columns(word: str) -> None:
    assert ink_columns(word) <= PAPER.columns


def test_most_of_the_six_letter_words_need_narrow_letters() -> None:
    narrowed = [word for word in SIX_LETTER_WORDS if paper_layout(word).narrowed]
    assert len(narrowed) >= 25
    assert {"window", "summer", "number", "always", "rhythm", "muffin"} <= set(narrowed)


@pytest.mark.parametrize(("word", "columns"), STILL_TOO_WIDE.items())
def test_a_word_too_wide_even_narrow_is_refused_counting_its_narrowest_form(
    word: str, columns: int
) -> None:
    with pytest.raises(WordMisfitError) as raised:
        paper_layout(word)
    assert raised.value.misfit.columns == columns
    assert f"needs {columns} x 10 cells (columns x rows) at letter height 10" in str(raised.value)
    assert "even with narrow letters" in str(raised.value)


def fits(word: str, names: list[str]) -> bool:
    """Whether the grid font's glyphs fit 32 columns: advances less the last letter's spacing."""
    metrics = load_font(grid_font_path())["hmtx"].metrics
    return sum(metrics[name][0] for name in names) // fontbuild.CELL - 1 <= PAPER.columns


def fewest_narrow_letters(word: str) -> int:
    """By trying every set of letters: the fewest that, narrow, make the word fit."""
    font = load_font(grid_font_path())
    names = [font.getBestCmap()[ord(c)] for c in word]
    narrowable = [i for i, name in enumerate(names) if name + NARROW_SUFFIX in font["hmtx"].metrics]
    for count in range(len(narrowable) + 1):
        for chosen in itertools.combinations(narrowable, count):
            trial = [n + NARROW_SUFFIX if i in chosen else n for i, n in enumerate(names)]
            if fits(word, trial):
                return count
    raise AssertionError(word)


@pytest.mark.parametrize("word", SIX_LETTER_WORDS + FIVE_LETTER_CAPITALS + SIX_LETTER_CAPITALS)
def test_the_fewest_letters_are_narrowed(word: str) -> None:
    layout = paper_layout(word)
    assert len(layout.narrowed) == fewest_narrow_letters(word)
    drawn = [name for name, _ in layout.glyphs]
    assert [i for i, name in enumerate(drawn) if name.endswith(NARROW_SUFFIX)] == list(
        layout.narrowed
    )


@pytest.mark.parametrize(
    ("word", "narrow"),
    [
        ("window", "wdow"),  # both w first (2 columns each), then d before o, by stroke
        ("summer", "summer"),  # every letter, the only way to 32
        ("number", "mber"),  # m first, then b, e and r keep 2-cell strokes better than n or u
        ("across", "r"),  # one column: r and s keep every stroke 2 thick, and r ranks first
        ("WORLD", "W"),
        ("WATER", "T"),  # T and W save two columns each; T keeps its strokes 2 thick
    ],
)
def test_the_narrowing_order(word: str, narrow: str) -> None:
    layout = paper_layout(word)
    assert "".join(word[i] for i in layout.narrowed) == narrow


@pytest.mark.parametrize("word", ["hello", "light", "world", "yellow", "planet", "friend", "red"])
def test_a_word_that_fits_in_regular_glyphs_is_unchanged(word: str, plain_font: Path) -> None:
    assert paper_layout(word).narrowed == ()
    assert word_coverage(word, PAPER).tobytes() == word_coverage(word, PAPER, plain_font).tobytes()


def test_a_font_without_narrow_glyphs_refuses_the_word_as_before(plain_font: Path) -> None:
    with pytest.raises(WordMisfitError) as raised:
        paper_layout("window", plain_font)
    message = str(raised.value)
    assert "text 'window' needs 38 x 10 cells (columns x rows) at letter height 10, but" in message
    assert "narrow" not in message and "use --square 22 " in message


def test_the_largest_square_counts_the_narrowest_form() -> None:
    with pytest.raises(WordMisfitError) as raised:
        paper_layout("WINDOW")
    # 37 columns fit at m = 22 (38 columns); at m = 23 there are 36.
    assert raised.value.misfit.largest_square() == 22
    # There, 38 columns need only 6 of the 7 columns narrowing can save: W, W and two more.
    layout = layout_word("WINDOW", Geometry(800, 600, 22), grid_font_path(), 10.0)
    assert len(layout.narrowed) == 4


def test_an_offset_that_needs_room_narrows_more_letters() -> None:
    plain = paper_layout("winter")
    moved = layout_word("winter", PAPER, grid_font_path(), 10.0, (2, 0))
    assert len(plain.narrowed) == 1 < len(moved.narrowed)


def test_the_cli_notes_the_narrowed_letters(run_cli, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    status, _, err = run_cli("render", "--text", "window", "-o", tmp_path / "w.json")
    assert status == 0
    assert err.splitlines() == [
        "afterimage-video: note: text 'window': 4 letters (w, d, o, w) drawn narrow to fit"
        " the grid; in regular letters it needs 38 columns"
    ]
    status, _, err = run_cli("render", "--text", "hello", "-o", tmp_path / "h.json")
    assert (status, err) == (0, "")


def rows_of(pattern: str) -> str:
    """A glyph's rows: the pattern above the baseline, nothing in the descender."""
    blank = "." * len(pattern)
    return "\n".join([pattern] * fontbuild.ROWS_ABOVE + [blank] * fontbuild.ROWS_BELOW)


@pytest.fixture(scope="module")
def spaced_font(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """'a' 3 cells wide (narrow 2) and a space of 4 cells (narrow 1): the space saves most."""
    source = "\n\n".join(
        [
            f"char a\n{rows_of('###')}",
            f"char a narrow\n{rows_of('##')}",
            f"char space\n{rows_of('....')}",
            f"char space narrow\n{rows_of('.')}",
        ]
    )
    path = tmp_path_factory.mktemp("spaced") / "spaced.ttf"
    path.write_bytes(fontbuild.build_font(source))
    return path


@pytest.mark.parametrize("word", ["aa ", " aa", "  aa  "])
def test_a_narrow_space_outside_the_ink_is_not_counted_as_room(
    word: str, spaced_font: Path
) -> None:
    # "aa" takes 7 columns (3 + 1 + 3); the grid has 6. The spaces around it save
    # the most advance but no ink: one narrow 'a' is the fewest.
    layout = layout_word(word, Geometry(150, 300, 25), spaced_font, 10.0)
    assert [word[i] for i in layout.narrowed] == ["a"]


def test_a_narrow_space_inside_the_word_makes_room(spaced_font: Path) -> None:
    # "a a" takes (3 + 1) + (4 + 1) + 3 = 12 columns, 9 with the space narrow: 10 fit.
    layout = layout_word("a a", Geometry(250, 300, 25), spaced_font, 10.0)
    assert layout.narrowed == (1,)


def test_the_search_for_the_fewest_takes_few_measurements() -> None:
    measured: list[int] = []

    def cells_with(positions: tuple[int, ...]) -> tuple[int, int]:
        measured.append(len(positions))
        return 10_000 - len(positions), 10  # every narrow letter saves a column

    order = tuple(range(4000))
    wide = Geometry(8192, 600, 1)  # 8192 columns: 1808 letters must go narrow
    fewest = fewest_narrow(cells_with, order, wide, NO_OFFSET)
    assert fewest is not None and len(fewest) == 10_000 - 8192
    assert len(measured) <= 14  # log2(4000) + 2, not one for every letter


def test_a_long_word_is_narrowed_quickly() -> None:
    # 1600 letters in 9688 columns, 1496 of them narrow to fit 8192: measured a few
    # times, not once for every letter (that took 20 s).
    word = ("abdeghknopqrsuvxyz" * 100)[:1600]
    started = time.perf_counter()
    layout = layout_word(word, Geometry(8192, 600, 1), grid_font_path(), 10.0)
    assert len(layout.narrowed) == 1496
    assert time.perf_counter() - started < 5


def test_an_offset_past_the_edge_counts_the_word_with_its_letters_narrow() -> None:
    with pytest.raises(FitError) as raised:
        layout_word("window", PAPER, grid_font_path(), 10.0, (1, 0))
    message = str(raised.value)
    assert message.startswith(
        "text 'window' even with 5 letters narrow takes 31 x 10 cells (columns x rows) at"
        " offset 1,0 and reaches past the grid of 32 x 24 cells"
    )
    assert message.endswith("use a smaller --offset, a shorter word or a smaller --letter-height")
