"""ASCII grids: one character a cell, legends, placement and the text round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image
from shapes_helpers import SMALL

from afterimage_video.errors import FitError, ShapeError
from afterimage_video.shapes.grids.asciigrid import (
    BACKGROUND,
    LegendColour,
    format_grid,
    parse_legend_line,
    parse_rank_grid,
)
from afterimage_video.shapes.target import GridTarget, target_grid, target_layer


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


# ---------------------------------------------------------------- a grid file's own legend

SHAPE = "legend: # = 2, o = 3, . = background\n.#.\n#o#\n"


def _block(layer_ranks: np.ndarray, rows: slice, columns: slice) -> list[list[int]]:
    return layer_ranks[rows, columns].tolist()


def test_a_file_carries_its_own_legend(tmp_path: Path) -> None:
    path = tmp_path / "shape.txt"
    path.write_text(SHAPE, encoding="utf-8")
    layer = target_layer(GridTarget(path), SMALL, 3)
    # A 3 x 2 block: columns 10 - 1 .. 11, rows 8 - 1 .. 8.
    assert _block(layer.ranks, slice(7, 9), slice(9, 12)) == [[1, 2, 1], [2, 3, 2]]
    assert layer.drawn.sum() == 4 and (layer.ranks != 1).sum() == 4


def test_a_preset_legend_overrides_the_files(tmp_path: Path) -> None:
    path = tmp_path / "shape.txt"
    path.write_text(SHAPE, encoding="utf-8")
    legend = (("#", 3), ("o", BACKGROUND), (".", 2))
    layer = target_layer(GridTarget(path, legend=legend), SMALL, 3)
    assert _block(layer.ranks, slice(7, 9), slice(9, 12)) == [[2, 3, 2], [3, 1, 3]]


def test_quoted_characters_and_several_legend_lines(tmp_path: Path) -> None:
    path = tmp_path / "quoted.txt"
    path.write_text("legend: ',' = 2, '=' = 3\nlegend: ' ' = background, \"'\" = 2\n,= '\n")
    layer = target_layer(GridTarget(path), SMALL, 3)
    assert _block(layer.ranks, slice(8, 9), slice(8, 12)) == [[2, 3, 1, 2]]


def test_digits_are_not_in_a_legend_of_ones_own(tmp_path: Path) -> None:
    path = tmp_path / "shape.txt"
    path.write_text("legend: # = 2\n#1\n", encoding="utf-8")
    with pytest.raises(ShapeError, match=r"shape.txt line 2, column 2: '1' is not in the legend"):
        target_grid(GridTarget(path), SMALL, 2)


def test_short_lines_are_background_whatever_the_legend(tmp_path: Path) -> None:
    path = tmp_path / "ragged.txt"
    path.write_text("legend: # = 2\n###\n#\n", encoding="utf-8")
    layer = target_layer(GridTarget(path), SMALL, 2)
    assert _block(layer.ranks, slice(7, 9), slice(9, 12)) == [[2, 2, 2], [2, 1, 1]]


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("legend: # = 2\n#x\n", r"bad.txt line 2, column 2: 'x' is not in the legend \('#'\)"),
        ("legend: # = 0\n#\n", r"bad.txt line 1: legend '#' = '0': give a level >= 1"),
        (
            "legend: # = light\n#\n",
            r"line 1: legend '#' = 'light': give a level >= 1, 'background' or a CSS colour",
        ),
        ("legend: # = #ff000080\n#\n", r"line 1: legend '#' = '#ff000080' is partly transparent"),
        ("legend: # = rgb(255, 0\n#\n", r"line 1: cannot read the legend at '# = rgb\(255, 0'"),
        ("legend: # 2\n#\n", r"line 1: cannot read the legend at '# 2'"),
        ("legend: ## = 2\n#\n", r"line 1: cannot read the legend at '## = 2'"),
        ("legend:\n#\n", r"bad.txt line 1: an empty legend"),
        ("legend: # = 2\nlegend: # = 3\n#\n", r"line 2: the legend gives '#' twice"),
        ("legend: # = 2\n#\nlegend: o = 3\n", r"line 3: legend lines come before the grid's rows"),
        ("legend: # = 2\n", r"bad.txt: the grid is empty"),
        ("legend: # = 5\n#\n", r"line 2, column 1: '#' stands for level 5, outside 1..3"),
    ],
)
def test_legend_errors_name_the_line(tmp_path: Path, text: str, match: str) -> None:
    path = tmp_path / "bad.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ShapeError, match=match):
        target_grid(GridTarget(path), SMALL, 3)


def test_a_legend_grid_from_the_command_line(
    tmp_path: Path,
    run_cli,  # type: ignore[no-untyped-def]
) -> None:
    path = tmp_path / "shape.txt"
    path.write_text(SHAPE, encoding="utf-8")
    out = tmp_path / "out.json"
    stills = tmp_path / "stills"
    status, _, err = run_cli(
        "render", "--grid", path, "--rules", "f3", "--stills", stills, "-o", out
    )
    assert status == 0, err
    target = np.asarray(Image.open(stills / "target-1.png"))
    # 800 x 600 at m = 25: the crosshair at (400, 300); the block's '#o#' row is the row
    # below it, columns 15..17, so the 'o' (a3, white) cell spans x 400..424, y 300..324.
    assert target[312, 412].tolist() == [255, 255, 255]
    assert target[312, 387].tolist() == [128, 128, 128]  # '#', a2 of three levels
    assert target[287, 387].tolist() == [0, 0, 0]  # '.', the background a1


def test_a_legend_grid_in_a_preset_with_and_without_a_legend_table(
    tmp_path: Path,
    run_cli,  # type: ignore[no-untyped-def]
) -> None:
    (tmp_path / "shape.txt").write_text(SHAPE, encoding="utf-8")
    for name, entry, expected in (
        ("own", '{grid = "shape.txt"}', [255, 255, 255]),
        (
            "over",
            '{grid = "shape.txt", legend = {"#" = 2, "o" = 1, "." = "background"}}',
            [0, 0, 0],
        ),
    ):
        preset = tmp_path / f"{name}.toml"
        preset.write_text(f'title = "t"\nrules = "f3"\ntargets = [{entry}]\n', encoding="utf-8")
        stills = tmp_path / name
        status, _, err = run_cli("render", preset, "--stills", stills, "-o", tmp_path / "o.json")
        assert status == 0, err
        target = np.asarray(Image.open(stills / "target-1.png"))
        assert target[312, 412].tolist() == expected


def test_a_grid_file_of_one_level_is_refused_like_a_drawing(tmp_path: Path) -> None:
    path = tmp_path / "flat.txt"
    path.write_text("111\n111\n", encoding="utf-8")
    with pytest.raises(ShapeError) as raised:
        target_grid(GridTarget(path), SMALL, 2)
    assert str(raised.value).startswith(
        f"grid {path}: every cell is at level 1, so nothing would show: its characters all"
        " stand for the background's level"
    )
    assert "--pattern solid:LEVEL" in str(raised.value)
    # The same rows on another background show.
    assert set(target_grid(GridTarget(path, background=2), SMALL, 2).flat) == {1, 2}


def test_rows_of_spaces_are_kept_where_the_legend_gives_a_space_a_level(tmp_path: Path) -> None:
    path = tmp_path / "spaces.txt"
    path.write_text("legend: # = 1, ' ' = 2\n#  #\n    \n    \n", encoding="utf-8")
    layer = target_layer(GridTarget(path, background=1), SMALL, 2)
    rows, columns = np.nonzero(layer.drawn)
    # Three rows of four cells, centred: the two trailing rows of spaces are level 2.
    assert (rows.max() - rows.min() + 1, columns.max() - columns.min() + 1) == (3, 4)
    block = layer.ranks[rows.min() : rows.max() + 1, columns.min() : columns.max() + 1]
    assert block.tolist() == [[1, 2, 2, 1], [2, 2, 2, 2], [2, 2, 2, 2]]
    # Under the default legend, where a space is background, trailing blank lines are no rows.
    plain = tmp_path / "plain.txt"
    plain.write_text("2112\n    \n  \n", encoding="utf-8")
    drawn = target_layer(GridTarget(plain), SMALL, 2).drawn
    assert np.nonzero(drawn)[0].max() - np.nonzero(drawn)[0].min() == 0


def test_a_legend_names_colours_beside_levels_and_the_background() -> None:
    entries = parse_legend_line(
        " r = #ff0000, g = rgb(0, 128, 0), ',' = orange, 2 = 2, . = background", "g"
    )
    assert entries == [
        ("r", LegendColour("#ff0000", (255, 0, 0))),
        ("g", LegendColour("rgb(0, 128, 0)", (0, 128, 0))),
        (",", LegendColour("orange", (255, 165, 0))),
        ("2", 2),
        (".", BACKGROUND),
    ]


def test_in_grey_a_legend_colour_is_the_level_its_lightness_is_nearest(tmp_path: Path) -> None:
    path = tmp_path / "g.txt"
    # f3's three levels: black and red (0.21) a1, grey 50 % (0.5) a2, yellow (0.93) a3.
    path.write_text("legend: k = black, r = red, g = #808080, y = yellow\nkrgy\n")
    ranks = target_grid(GridTarget(path), SMALL, 3)
    row, left = SMALL.rows_above, SMALL.columns_left - 2
    assert ranks[row, left : left + 4].tolist() == [1, 1, 2, 3]


def test_in_grey_a_grid_whose_colours_all_fall_to_the_background_says_why(tmp_path: Path) -> None:
    path = tmp_path / "g.txt"
    path.write_text("legend: r = red, . = background\n.r.\n")  # red's lightness 0.21: f6's a1
    with pytest.raises(ShapeError, match=r"every cell is at level 1.*lightness.*--channels rgb"):
        target_grid(GridTarget(path), SMALL, 2)
