"""ASCII grids: one character a cell, legends, placement and the text round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from shapes_helpers import SMALL

from afterimage_video.asciigrid import BACKGROUND, format_grid, parse_rank_grid
from afterimage_video.errors import FitError, ShapeError
from afterimage_video.target import GridTarget, target_grid, target_layer


@given(
    arrays(np.int64, st.tuples(st.integers(1, 12), st.integers(1, 12)), elements=st.integers(1, 9))
)
def test_format_then_parse_is_the_same_grid(ranks: np.ndarray) -> None:
    np.testing.assert_array_equal(parse_rank_grid(format_grid(ranks), "t"), ranks)


def test_format_writes_one_digit_a_cell() -> None:
    assert format_grid(np.array([[1, 2, 3], [3, 2, 1]])) == "123\n321\n"


def test_a_full_size_grid_file_round_trips_through_a_target(tmp_path: Path) -> None:
    ranks = np.random.default_rng(5).integers(1, 4, size=SMALL.shape)
    path = tmp_path / "full.txt"
    path.write_text(format_grid(ranks), encoding="utf-8")
    np.testing.assert_array_equal(target_grid(GridTarget(path), SMALL, 3), ranks)


def test_a_small_block_is_centred_and_padded_with_background(tmp_path: Path) -> None:
    path = tmp_path / "small.txt"
    # Ragged and trimmed lines: short rows are padded with background, blank tail lines dropped.
    path.write_text("22\n2.2\n 2\n\n\n", encoding="utf-8")
    layer = target_layer(GridTarget(path, background=1), SMALL, 2)
    # A 3 x 3 block: columns 10 - 1 .. 11, rows 8 - 1 .. 9.
    expected = np.ones(SMALL.shape, dtype=np.int64)
    expected[7, 9:11] = 2
    expected[8, [9, 11]] = 2
    expected[9, 10] = 2
    np.testing.assert_array_equal(layer.ranks, expected)
    np.testing.assert_array_equal(layer.drawn, expected == 2)


def test_offset_and_background(tmp_path: Path) -> None:
    path = tmp_path / "dot.txt"
    path.write_text("1", encoding="utf-8")
    grid = target_grid(GridTarget(path, offset=(-10, 7), background=3), SMALL, 3)
    assert grid[15, 0] == 1 and (grid == 1).sum() == 1 and (grid == 3).sum() == grid.size - 1


def test_custom_legend(tmp_path: Path) -> None:
    path = tmp_path / "art.txt"
    path.write_text("#+-\n", encoding="utf-8")
    legend = (("#", 3), ("+", 2), ("-", BACKGROUND))
    layer = target_layer(GridTarget(path, legend=legend, background=1), SMALL, 3)
    assert layer.ranks[8, 9:12].tolist() == [3, 2, 1]
    assert layer.drawn[8, 9:12].tolist() == [True, True, False]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("12\n1x\n", r"line 2, column 2: 'x' is not in the legend"),
        ("1\t2\n", r"line 1, column 2: a tab"),
        ("\n\n", "the grid is empty"),
        ("14\n", r"line 1, column 2: '4' stands for level 4, outside 1..3"),
    ],
)
def test_grid_errors_name_the_place(tmp_path: Path, text: str, match: str) -> None:
    path = tmp_path / "bad.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ShapeError, match=f"bad.txt.*{match}"):
        target_grid(GridTarget(path), SMALL, 3)


def test_a_grid_larger_than_the_image_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "wide.txt"
    path.write_text("1" * 21, encoding="utf-8")
    with pytest.raises(FitError, match="takes 21 x 1 cells"):
        target_grid(GridTarget(path), SMALL, 2)


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin.txt"
    path.write_bytes(b"1\xe92\n")
    with pytest.raises(ShapeError, match=r"latin\.txt: not UTF-8 text"):
        target_grid(GridTarget(path), SMALL, 2)


def test_a_uniform_grid_is_allowed() -> None:
    # The paper's all-a1 / all-a2 calibration patterns (Section 2.4.1) are uniform on purpose.
    assert parse_rank_grid("22\n22\n", "t").tolist() == [[2, 2], [2, 2]]


def test_a_grid_too_large_is_told_that_grids_are_not_scaled(tmp_path: Path) -> None:
    path = tmp_path / "wide.txt"
    path.write_text("1" * 21, encoding="utf-8")
    with pytest.raises(FitError) as raised:
        target_grid(GridTarget(path), SMALL, 2)
    message = str(raised.value)
    assert message.endswith(
        ": an ASCII grid is not scaled: use a smaller --square (more cells) or a grid of"
        " fewer columns or rows"
    )
    assert "--fit" not in message


def test_a_grid_moved_off_the_image_is_told_to_move_less(tmp_path: Path) -> None:
    path = tmp_path / "small.txt"
    path.write_text("11\n11\n", encoding="utf-8")
    with pytest.raises(FitError, match=r"reaches past the grid .*: use a smaller --offset$"):
        target_grid(GridTarget(path, offset=(10, 0)), SMALL, 2)
