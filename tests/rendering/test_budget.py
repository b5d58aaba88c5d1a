"""A render's cells and images are bounded before any work, with the numbers and advice."""

from __future__ import annotations

import numpy as np
import pytest

from afterimage_video.errors import FitError, InputError
from afterimage_video.grid import Geometry
from afterimage_video.rendering.budget import MAX_CELLS, check_budget, smallest_square
from afterimage_video.shapes.target import TextTarget, target_grid
from afterimage_video.shapes.text import text


def test_too_many_cells_are_refused_with_the_square_that_would_do(run_cli) -> None:  # type: ignore[no-untyped-def]
    # 8192 x 8192 in 1-px squares: 67 million cells (this took 8 GB, or crashed in FreeType).
    argv = ("--size", "8192x8192", "--square", "1", "--blur", "1", "-o", "o.json")
    status, _, err = run_cli("render", "--pattern", "checkerboard:1", *argv)
    assert status == 2
    assert err.splitlines()[-1] == (
        "afterimage-video: error: square 1 at 8192x8192 px makes 8192 x 8192 = 67,108,864"
        " cells, more than the 1,048,576 a render may have; use --square 8 or larger"
    )
    assert smallest_square(8192, 8192) == 8
    check_budget(Geometry(8192, 8192, 8), 1)  # exactly at the bound: accepted
    with pytest.raises(InputError):
        check_budget(Geometry(8192, 8192, 7), 1)


@pytest.mark.parametrize(("size", "most"), [((3840, 2160), 11), ((800, 600), 209)])
def test_too_many_targets_for_the_size_are_refused(size: tuple[int, int], most: int) -> None:
    geometry = Geometry(*size, 25)
    check_budget(geometry, most)
    with pytest.raises(InputError) as raised:
        check_budget(geometry, most + 1)
    assert f"use at most {most} targets at this size, or a smaller --size" in str(raised.value)
    assert str(raised.value).startswith(f"{most + 1} targets at {size[0]}x{size[1]} px make")


def test_the_smallest_square_keeps_every_size_within_the_cells() -> None:
    for width, height in [(8192, 8192), (8192, 16), (1025, 1024), (3840, 2160), (16, 16)]:
        square = smallest_square(width, height)
        cells = Geometry(width, height, square)
        assert cells.columns * cells.rows <= MAX_CELLS
        if square > 1:
            smaller = Geometry(width, height, square - 1)
            assert smaller.columns * smaller.rows > MAX_CELLS


def test_a_word_is_drawn_in_its_box_only_and_its_samples_are_bounded(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # "hi" on a grid of 1024 x 1024 cells: the whole grid at 8 x 8 samples a cell would be
    # 67 million samples; the word's box takes a few thousand, and the cells are the same
    # as on a small grid, moved.
    large = target_grid(TextTarget("hi"), Geometry(8192, 8192, 8), 2)
    small = target_grid(TextTarget("hi"), Geometry(800, 600, 25), 2)
    assert int((large != large[0, 0]).sum()) == int((small != small[0, 0]).sum()) > 0
    monkeypatch.setattr(text, "MAX_TEXT_SAMPLES", 1000)
    # Where FreeType draws (a letter height whose glyph cells are not whole grid cells),
    # its samples are bounded; the grid font's cells stamped at 10 take none.
    with pytest.raises(FitError, match=r"needs [\d,]+ samples to draw \(8 x 8 a cell\), more"):
        target_grid(TextTarget("hi", letter_height=12.5), Geometry(800, 600, 25), 2)
    assert np.array_equal(target_grid(TextTarget("hi"), Geometry(800, 600, 25), 2), small)
