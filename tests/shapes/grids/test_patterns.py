"""Built-in patterns and a symbol over a pattern (Video Examples I and II)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from shapes_helpers import SMALL, write_svg

from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.grids.patterns import pattern_ranks
from afterimage_video.shapes.target import GridTarget, PatternTarget, SvgTarget, target_grid


def test_checkerboard_period_one_starts_at_the_crosshair() -> None:
    grid = target_grid(PatternTarget("checkerboard"), SMALL, 2)
    # The cell right of and below the crosshair (row 8, column 10) is a1; neighbours alternate.
    assert grid[8, 10] == 1 and grid[8, 11] == 2 and grid[9, 10] == 2 and grid[7, 9] == 1
    assert grid[7, 10] == 2 and grid[8, 9] == 2
    assert (grid == 1).sum() == (grid == 2).sum() == 160


def test_checkerboard_period_two_has_two_by_two_squares() -> None:
    grid = target_grid(PatternTarget("checkerboard", period=2), SMALL, 2)
    np.testing.assert_array_equal(grid[8:12, 10:14], [[1, 1, 2, 2]] * 2 + [[2, 2, 1, 1]] * 2)
    np.testing.assert_array_equal(grid[6:8, 8:10], [[1, 1], [1, 1]])


def test_the_crosshair_is_a_square_corner_even_with_cut_border_cells() -> None:
    geometry = Geometry(800, 600, 30)  # 400 / 30: 13 1/3 cells left of the crosshair
    grid = pattern_ranks("checkerboard", geometry, 1, "vertical", (1, 2))
    row, column = geometry.rows_above, geometry.columns_left
    assert grid[row, column] == 1 and grid[row - 1, column - 1] == 1
    assert grid[row - 1, column] == 2


@pytest.mark.parametrize(
    ("direction", "axis"),
    [("vertical", 1), ("horizontal", 0)],
)
def test_stripes(direction: str, axis: int) -> None:
    grid = target_grid(PatternTarget("stripes", period=2, direction=direction), SMALL, 2)
    line = grid[8, 6:14] if axis == 1 else grid[4:12, 10]
    assert line.tolist() == [1, 1, 2, 2, 1, 1, 2, 2]
    other = grid[:, 10] if axis == 1 else grid[8, :]
    assert len(set(other.tolist())) == 1  # constant along the stripes


def test_three_levels_cycle() -> None:
    grid = target_grid(PatternTarget("stripes", levels=(1, 2, 3)), SMALL, 3)
    assert grid[0, 10:16].tolist() == [1, 2, 3, 1, 2, 3]


def test_solid() -> None:
    assert set(target_grid(PatternTarget("solid", levels=(2,)), SMALL, 3).flat) == {2}


def test_pattern_levels_must_be_the_rule_sets() -> None:
    with pytest.raises(ShapeError, match=r"pattern checkerboard: level 3 is outside 1..2"):
        target_grid(PatternTarget("checkerboard", levels=(1, 3)), SMALL, 2)


def test_symbol_over_checkerboard(tmp_path: Path) -> None:
    # Video Example II: a symbol on a regular pattern. A white 4 x 4 square at fit 4 covers
    # rows 6..9, columns 8..11 at a2; the checkerboard of period 2 shows everywhere else.
    symbol = write_svg(tmp_path, '<rect width="4" height="4" fill="white"/>')
    spec = PatternTarget("checkerboard", period=2, symbol=SvgTarget(symbol, fit=4))
    grid = target_grid(spec, SMALL, 2)
    plain = target_grid(PatternTarget("checkerboard", period=2), SMALL, 2)
    expected = plain.copy()
    expected[6:10, 8:12] = 2
    np.testing.assert_array_equal(grid, expected)


def test_a_black_symbol_keeps_its_own_level(tmp_path: Path) -> None:
    symbol = write_svg(tmp_path, '<rect width="4" height="4"/>')  # black: a1, even on a1 squares
    spec = PatternTarget("checkerboard", period=2, levels=(2, 3), symbol=SvgTarget(symbol, fit=4))
    grid = target_grid(spec, SMALL, 3)
    assert set(grid[6:10, 8:12].flat) == {1}
    assert set(grid.flat) == {1, 2, 3}


def test_grid_symbol_background_lets_the_pattern_through(tmp_path: Path) -> None:
    path = tmp_path / "cross.txt"
    path.write_text(".3.\n333\n.3.\n", encoding="utf-8")
    grid = target_grid(PatternTarget("stripes", symbol=GridTarget(path)), SMALL, 3)
    plain = target_grid(PatternTarget("stripes"), SMALL, 3)
    assert grid[7, 9] == plain[7, 9] and grid[7, 10] == 3 and grid[8, 9] == 3
