"""SVG drawings: golden grids, fill-to-level mapping, transforms, strokes and fitting."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from shapes_helpers import DATA, SMALL, golden, write_svg

from afterimage_video.errors import FitError, ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rules.properties import background_order
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS
from afterimage_video.shapes.fit import place_drawing
from afterimage_video.shapes.raster.raster import Window, render_outline
from afterimage_video.shapes.svg.drawing import parse_svg
from afterimage_video.shapes.svg.values import parse_transform
from afterimage_video.shapes.target import SvgTarget, target_grid, target_layer

# Every golden grid below was worked out by hand from its drawing (one unit is one
# cell at fit 20, see shapes_helpers.SMALL), written by filling those rectangles,
# and never copied from the renderer's output:
# - shapes.txt: rects, the triangle (its slope-1/2 edge leaves 3/4 or 1/4 of the
#   edge cells covered: rows 8, 9, 10 reach columns 6, 4, 2), a butt-capped
#   line 2 wide and a path; the circle's cells are those a 400 x 400 point count
#   finds at least half inside it (re-checked by test_golden_circle_is_the_point_count);
# - transforms.txt: each element's cells from applying its transform by hand
#   (comments in transforms.svg), the skew's edge cells being 3/4 or 1/4 covered;
# - fillrule.txt: the even-odd ring, the non-zero square, the reversed-hole ring;
# - threetone.txt: each fill's Rec. 709 luma to the nearest of three levels
#   (comments in threetone.svg) on the a2 canvas of its background rectangle;
# - strokes.txt: bands half the stroke width either side of each line, caps and
#   the miter corner as in strokes.svg's comments (a round cap's quarter disc
#   covers pi/4 of its cell, so it is in).
GOLDEN_SVGS = [
    ("shapes", 2),
    ("transforms", 2),
    ("fillrule", 2),
    ("threetone", 3),
    ("strokes", 2),
]


@pytest.mark.parametrize(("name", "levels"), GOLDEN_SVGS)
def test_svg_matches_its_golden_grid(name: str, levels: int) -> None:
    grid = target_grid(SvgTarget(DATA / f"{name}.svg", fit=20), SMALL, levels)
    np.testing.assert_array_equal(grid, golden(f"{name}.txt"))


def test_golden_circle_is_the_point_count() -> None:
    # The circle of shapes.svg, centre (14, 5), radius 3, counted independently.
    expected = golden("shapes.txt")
    samples = (np.arange(200) + 0.5) / 200
    for row in range(1, 9):
        for column in range(10, 19):
            ys, xs = row + samples[:, None], column + samples[None, :]
            inside = ((xs - 14) ** 2 + (ys - 5) ** 2 <= 9).mean() >= 0.5
            assert (expected[row, column] == 2) == inside, (row, column)


def test_background_rectangle_sets_the_background_and_not_the_size(tmp_path: Path) -> None:
    # A white canvas rect and a black 4 x 2 rect: black a1 on white a2, and the fit is
    # to the black rect alone (at fit 8 it spans 8 x 4 cells).
    path = write_svg(
        tmp_path,
        '<rect width="20" height="16" fill="#fff"/><rect x="3" y="3" width="4" height="2"/>',
    )
    grid = target_grid(SvgTarget(path, fit=8), SMALL, 2)
    expected = np.full(SMALL.shape, 2)
    expected[6:10, 6:14] = 1
    np.testing.assert_array_equal(grid, expected)


def test_a_percent_background_rectangle_is_the_canvas(tmp_path: Path) -> None:
    path = write_svg(
        tmp_path,
        '<rect width="100%" height="100%" fill="white"/><rect x="10%" width="4" height="2"/>',
    )
    grid = target_grid(SvgTarget(path, fit=8), SMALL, 2)
    expected = np.full(SMALL.shape, 2)
    expected[6:10, 6:14] = 1
    np.testing.assert_array_equal(grid, expected)


def test_percent_lengths_need_a_viewport(tmp_path: Path) -> None:
    path = tmp_path / "free.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg"><rect width="50%" height="4"/></svg>',
        encoding="utf-8",
    )
    with pytest.raises(ShapeError, match=r"<rect>: width='50%' is not a length .*viewBox"):
        target_grid(SvgTarget(path), SMALL, 2)


def test_explicit_background_beats_the_background_rectangle(tmp_path: Path) -> None:
    path = write_svg(
        tmp_path,
        '<rect width="20" height="16" fill="#fff"/><rect x="3" y="3" width="4" height="2"/>',
    )
    grid = target_grid(SvgTarget(path, fit=8, background=3), SMALL, 3)
    assert set(np.unique(grid).tolist()) == {1, 3}


def test_level_draws_every_shape_at_one_level(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="2" height="2"/><rect x="4" width="2" height="2"/>')
    grid = target_grid(SvgTarget(path, fit=6, level=3, background=2), SMALL, 3)
    expected = np.full(SMALL.shape, 2)
    expected[7:9, 7:9] = 3
    expected[7:9, 11:13] = 3
    np.testing.assert_array_equal(grid, expected)


def test_a_black_logo_on_nothing_gets_the_level_it_does_not_use_as_background(
    tmp_path: Path,
) -> None:
    path = write_svg(tmp_path, '<circle cx="5" cy="5" r="4"/>')
    grid = target_grid(SvgTarget(path), SMALL, 2)
    assert set(np.unique(grid).tolist()) == {1, 2}
    assert (grid == 1).sum() > 50 and (grid == 2).sum() > (grid == 1).sum()


def test_a_black_and_white_logo_with_f3_lies_on_its_most_ambiguous_level(
    tmp_path: Path,
) -> None:
    # Section 2.4.1: a1 and a3 show as solid greys in the bias and trigger images, a2
    # spreads both biases and both triggers at random; the logo's background is a2.
    path = write_svg(
        tmp_path,
        '<circle cx="5" cy="5" r="4"/><rect x="3" y="3" width="4" height="4" fill="#fff"/>',
    )
    rendered = render(RenderSettings(targets=(SvgTarget(path),), rules=BUILTIN_RULE_SETS["f3"]))
    (grid,) = rendered.targets
    assert background_order(BUILTIN_RULE_SETS["f3"])[0] == 2
    counts = {level: int((grid == level).sum()) for level in (1, 2, 3)}
    assert counts[2] > counts[1] > 0 and counts[3] > 0
    assert grid[0, 0] == grid[-1, -1] == 2


def test_a_drawing_that_takes_every_level_lies_on_the_best_background(tmp_path: Path) -> None:
    path = write_svg(
        tmp_path, '<rect width="4" height="4"/><rect x="6" width="4" height="4" fill="#fff"/>'
    )
    assert target_grid(SvgTarget(path), SMALL, 2, order=(2, 1))[0, 0] == 2
    assert target_grid(SvgTarget(path), SMALL, 2, order=(1, 2))[0, 0] == 1


def test_a_background_rectangle_and_a_given_background_come_before_the_free_level(
    tmp_path: Path,
) -> None:
    black_canvas = write_svg(
        tmp_path, '<rect width="20" height="16"/><circle cx="5" cy="5" r="4"/>'
    )
    with pytest.raises(ShapeError, match=r"every cell is at level 1.*--background-level"):
        target_grid(SvgTarget(black_canvas), SMALL, 2)
    circle = write_svg(tmp_path, '<circle cx="5" cy="5" r="4" fill="#fff"/>', "white.svg")
    assert target_grid(SvgTarget(circle, background=1), SMALL, 2)[0, 0] == 1


def test_a_black_logo_shows_on_a_light_background(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<circle cx="5" cy="5" r="4"/>')
    grid = target_grid(SvgTarget(path, background=2), SMALL, 2)
    assert (grid == 1).sum() > 50


@pytest.mark.parametrize(
    ("fill", "levels", "level"),
    [
        ("black", 2, 1),
        ("white", 2, 2),
        ("#7f7f7f", 2, 1),  # 127/255 < 1/2
        ("#808080", 2, 2),  # 128/255 > 1/2
        ("#3f3f3f", 3, 1),  # 0.247 < 1/4
        ("#404040", 3, 2),  # 0.251 > 1/4
        ("#bfbfbf", 3, 2),  # 0.749 < 3/4
        ("#c0c0c0", 3, 3),
        ("#00ff00", 3, 2),  # luma 0.7152
        ("#ff0000", 2, 1),  # luma 0.2126
        ("hsl(60, 100%, 50%)", 3, 3),  # yellow, luma 0.9278
        ("#555", 4, 2),  # 0.333: level 2 of 4 stands for exactly 1/3
    ],
)
def test_fill_lightness_picks_the_nearest_level(
    tmp_path: Path, fill: str, levels: int, level: int
) -> None:
    background = 1 if level != 1 else levels
    path = write_svg(tmp_path, f'<rect width="4" height="4" fill="{fill}"/>')
    grid = target_grid(SvgTarget(path, fit=4, background=background), SMALL, levels)
    assert grid[8, 10] == level  # a cell inside the square, right of and below the crosshair


def test_fit_default_leaves_a_two_cell_margin(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="10" height="10" fill="white"/>')
    layer = target_layer(SvgTarget(path), SMALL, 2)
    rows, columns = np.nonzero(layer.drawn)
    # 16 rows less 2 x 2 margin: 12 x 12 cells, centred on the crosshair at row 8, column 10.
    assert (rows.min(), rows.max(), columns.min(), columns.max()) == (2, 13, 4, 15)


def test_fit_n_spans_n_cells_and_offset_moves_by_cells(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="30" height="15" fill="white"/>')
    layer = target_layer(SvgTarget(path, fit=6, offset=(3, -2)), SMALL, 2)
    rows, columns = np.nonzero(layer.drawn)
    # 6 x 3 cells, left = 10 - 3 + 3, top = 8 - 1 - 2.
    assert (rows.min(), rows.max(), columns.min(), columns.max()) == (5, 7, 10, 15)


def test_odd_sizes_put_the_extra_cell_right_of_the_crosshair(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="5" height="3" fill="white"/>')
    layer = target_layer(SvgTarget(path, fit=5), SMALL, 2)
    rows, columns = np.nonzero(layer.drawn)
    assert (rows.min(), rows.max(), columns.min(), columns.max()) == (7, 9, 8, 12)


def test_a_shape_pushed_off_the_grid_is_refused(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="4" height="4" fill="white"/>')
    with pytest.raises(FitError, match="reaches past the grid"):
        target_grid(SvgTarget(path, fit=4, offset=(9, 0)), SMALL, 2)
    with pytest.raises(FitError, match="reaches past the grid"):
        target_grid(SvgTarget(path, fit=17), SMALL, 2)


def test_a_shape_too_thin_to_cover_a_cell_is_refused(tmp_path: Path) -> None:
    # A hairline 0.01 units thick across 10 units: 1/1000 of a cell at fit 10.
    path = write_svg(tmp_path, '<rect width="10" height="0.01" fill="white"/>')
    with pytest.raises(FitError, match="covers no cell"):
        target_grid(SvgTarget(path, fit=10), SMALL, 2)


@pytest.mark.parametrize(
    "body",
    [
        '<rect width="4" height="4" fill="none"/>',
        '<line x1="0" y1="0" x2="5" y2="5"/>',  # a line never fills, and has no stroke
        '<rect width="20" height="16" fill="white"/>',  # the background rectangle alone
        '<g style="display:none"><rect width="4" height="4"/></g>',
        "",
    ],
)
def test_a_drawing_of_nothing_is_refused(tmp_path: Path, body: str) -> None:
    path = write_svg(tmp_path, body)
    with pytest.raises(FitError, match="draws nothing"):
        target_grid(SvgTarget(path), SMALL, 2)


def test_later_shapes_cover_earlier_ones(tmp_path: Path) -> None:
    path = write_svg(
        tmp_path,
        '<rect width="4" height="4" fill="white"/><rect width="2" height="4" fill="#808080"/>',
    )
    grid = target_grid(SvgTarget(path, fit=4), SMALL, 3)
    np.testing.assert_array_equal(grid[6:10, 8:12], [[2, 2, 3, 3]] * 4)


def test_a_cell_shared_by_two_levels_takes_the_larger_share(tmp_path: Path) -> None:
    # In the cell at columns 10..11, white covers 0.3 and grey 0.7 (and the other way round
    # in the next drawing): the larger share decides.
    for split, level in ((10.3, 2), (10.7, 3)):
        body = (
            f'<rect x="0" width="{split}" height="1" fill="white"/>'
            f'<rect x="{split}" width="{20 - split}" height="1" fill="#808080"/>'
            '<rect y="15" width="1" height="1" fill="white"/>'
        )
        path = write_svg(tmp_path, body)
        grid = target_grid(SvgTarget(path, fit=20, background=1), SMALL, 3)
        assert grid[0, 10] == level


@pytest.mark.parametrize(
    ("paints", "levels", "level"),
    [
        # half shape, half canvas: in the shape, as for text
        ([("0", "10.5", "white")], 2, 2),
        # white on the left, grey on the right painted later: grey wins the cell
        ([("0", "10.5", "white"), ("10.5", "9.5", "#808080")], 3, 2),
        # grey on the right first, white on the left painted later: white wins
        ([("10.5", "9.5", "#808080"), ("0", "10.5", "white")], 3, 3),
    ],
)
def test_an_exact_tie_goes_to_the_paint_highest_up(
    tmp_path: Path, paints: list[tuple[str, str, str]], levels: int, level: int
) -> None:
    # The cell at columns 10..11 of row 0 is split at x = 10.5 exactly.
    body = '<rect x="19" y="15" width="1" height="1" fill="white"/>'
    for x, width, fill in paints:
        body += f'<rect x="{x}" width="{width}" height="1" fill="{fill}"/>'
    path = write_svg(tmp_path, body)
    grid = target_grid(SvgTarget(path, fit=20, background=1), SMALL, levels)
    assert grid[0, 10] == level


def test_geometry_with_cut_border_cells(tmp_path: Path) -> None:
    # 210 x 150 at m = 20: half cells at every border; the drawing still centres.
    geometry = Geometry(210, 150, 20)
    path = write_svg(tmp_path, '<rect width="4" height="2" fill="white"/>')
    layer = target_layer(SvgTarget(path, fit=4), geometry, 2)
    rows, columns = np.nonzero(layer.drawn)
    assert (geometry.columns_left, geometry.rows_above) == (6, 4)
    assert (rows.min(), rows.max(), columns.min(), columns.max()) == (3, 4, 4, 7)


# ---------------------------------------------------------------- transforms


def _apply(transform_text: str, point: tuple[float, float]) -> tuple[float, float]:
    x, y = parse_transform(transform_text, "test").transformPoint(point)
    return round(x, 9), round(y, 9)


@pytest.mark.parametrize(
    ("text", "point", "expected"),
    [
        ("translate(10)", (1, 1), (11, 1)),
        ("translate(10, -2)", (1, 1), (11, -1)),
        ("scale(2)", (1, 3), (2, 6)),
        ("scale(2 -1)", (1, 3), (2, -3)),
        ("rotate(90)", (1, 0), (0, 1)),  # y points down: a quarter turn clockwise on screen
        ("rotate(90 5 5)", (6, 5), (5, 6)),
        ("rotate(180, 1, 1)", (2, 1), (0, 1)),
        ("skewX(45)", (0, 1), (1, 1)),
        ("skewY(45)", (1, 0), (1, 1)),
        ("matrix(1 2 3 4 5 6)", (1, 1), (1 + 3 + 5, 2 + 4 + 6)),
        # A list applies right to left: first scale, then translate.
        ("translate(10,0) scale(2)", (1, 1), (12, 2)),
        ("scale(2) translate(10,0)", (1, 1), (22, 2)),
        ("translate(1,1),rotate(90)", (1, 0), (1, 2)),
        ("  ", (3, 4), (3, 4)),
    ],
)
def test_transform_lists(
    text: str, point: tuple[float, float], expected: tuple[float, float]
) -> None:
    assert _apply(text, point) == expected


@pytest.mark.parametrize(
    "text", ["rotate(", "spin(3)", "translate(1 2 3)", "scale()", "matrix(1,2)"]
)
def test_bad_transforms_name_the_element(tmp_path: Path, text: str) -> None:
    path = write_svg(tmp_path, f'\n<rect width="2" height="2" transform="{text}"/>')
    with pytest.raises(ShapeError, match=r"line 2: <rect>: transform"):
        target_grid(SvgTarget(path), SMALL, 2)


def test_group_transforms_compose_down_the_tree() -> None:
    svg = (
        b'<svg xmlns="http://www.w3.org/2000/svg"><g transform="translate(100 0)">'
        b'<g transform="rotate(90)"><rect width="10" height="1" transform="scale(2)"/></g>'
        b"</g></svg>"
    )
    drawing = parse_svg(svg, "t.svg")
    points = {p for _, args in drawing.paints[0].outline.ops for p in args}
    # scale(2): 20 x 2; rotate(90): x -2..0, y 0..20; translate: x 98..100.
    assert {(round(x, 9), round(y, 9)) for x, y in points} == {
        (100, 0),
        (100, 20),
        (98, 20),
        (98, 0),
    }


# ---------------------------------------------------------------- strokes and shapes


def _ink_area(tmp_path: Path, body: str, view_box: str = "0 0 20 16") -> float:
    """Drawn area in cells of a drawing pinned to the 20 x 16 grid by corner markers."""
    markers = '<rect width="1" height="1" fill="white"/>'
    markers += '<rect x="19" y="15" width="1" height="1" fill="white"/>'
    path = write_svg(tmp_path, markers + body, view_box=view_box)
    drawing = parse_svg(path.read_bytes(), "t.svg")
    placement = place_drawing((0, 0, 20, 16), SMALL, 20, (0, 0), "t")
    total = 0.0
    for paint in drawing.paints[2:]:
        coverage = render_outline(paint.outline, placement, Window(0, 16, 0, 20))
        total += float(coverage.sum()) / 64
    return total


@pytest.mark.parametrize(
    ("join", "area"),
    [
        # An L of two width-2 bands, 6 long each from the corner; the outer corner square
        # is 1 x 1: miter fills it, bevel half of it, round pi/4 of it.
        ("miter", 2 * 6 * 2 - 1 + 1),
        ("bevel", 2 * 6 * 2 - 1 + 0.5),
        ("round", 2 * 6 * 2 - 1 + math.pi / 4),
    ],
)
def test_stroke_joins(tmp_path: Path, join: str, area: float) -> None:
    body = (
        '<polyline points="5,4 11,4 11,10" fill="none" stroke="white" stroke-width="2"'
        f' stroke-linejoin="{join}"/>'
    )
    # Bands: 6 x 2 along y = 4 (x 5..11) and 2 x 6 along x = 11 (y 4..10) overlap in a 1 x 1.
    assert _ink_area(tmp_path, body) == pytest.approx(area, abs=0.02)


def test_miter_limit_bevels_a_sharp_corner(tmp_path: Path) -> None:
    sharp = '<polyline points="2,4 16,5 2,6" fill="none" stroke="white" stroke-width="1"'
    miter = _ink_area(tmp_path, sharp + ' stroke-miterlimit="100"/>')
    bevel = _ink_area(tmp_path, sharp + ' stroke-miterlimit="4"/>')
    # The miter tip of a corner this sharp reaches about 7 units past the vertex.
    assert miter - bevel > 2


def test_circle_and_ellipse_areas(tmp_path: Path) -> None:
    assert _ink_area(tmp_path, '<circle cx="10" cy="8" r="4" fill="white"/>') == pytest.approx(
        math.pi * 16, rel=0.01
    )
    ellipse = '<ellipse cx="10" cy="8" rx="6" ry="3" fill="white"/>'
    assert _ink_area(tmp_path, ellipse) == pytest.approx(math.pi * 18, rel=0.01)


def test_rounded_rect_and_arc_path(tmp_path: Path) -> None:
    rounded = '<rect x="4" y="4" width="10" height="6" rx="2" fill="white"/>'
    assert _ink_area(tmp_path, rounded) == pytest.approx(60 - (4 - math.pi) * 4, rel=0.01)
    # A half disc of radius 4 drawn with an arc command (svgLib's parse_path).
    half = '<path d="M 6 8 A 4 4 0 0 1 14 8 Z" fill="white"/>'
    assert _ink_area(tmp_path, half) == pytest.approx(math.pi * 8, rel=0.01)


def test_rx_larger_than_half_the_width_is_clamped(tmp_path: Path) -> None:
    pill = '<rect x="4" y="4" width="8" height="4" rx="10" ry="2" fill="white"/>'
    # rx clamps to 4 and ry is 2: an ellipse of 4 x 2 radii.
    assert _ink_area(tmp_path, pill) == pytest.approx(math.pi * 8, rel=0.01)


def test_polyline_fills_like_a_closed_polygon(tmp_path: Path) -> None:
    body = '<polyline points="4,4 12,4 4,12" fill="white"/>'
    assert _ink_area(tmp_path, body) == pytest.approx(32, abs=0.05)


def test_a_dot_path_with_round_caps_draws_a_disc(tmp_path: Path) -> None:
    dot = '<path d="M 10 8 Z" stroke="white" stroke-width="4" stroke-linecap="round"/>'
    assert _ink_area(tmp_path, dot) == pytest.approx(math.pi * 4, rel=0.02)


def test_units_convert_at_96_per_inch(tmp_path: Path) -> None:
    body = '<rect x="0.5in" y="1cm" width="10mm" height="12pt" fill="white"/>'
    drawing = parse_svg(write_svg(tmp_path, body).read_bytes(), "t.svg")
    xs = sorted({round(p[0], 6) for _, args in drawing.paints[0].outline.ops for p in args})
    ys = sorted({round(p[1], 6) for _, args in drawing.paints[0].outline.ops for p in args})
    assert xs == [48.0, round(48 + 96 / 2.54, 6)]
    assert ys == [round(96 / 2.54, 6), round(96 / 2.54 + 16, 6)]


# ---------------------------------------------------------------- advice in misfit errors


def test_a_hairline_at_the_default_fit_is_too_thin_for_the_grid(tmp_path: Path) -> None:
    # The default fit is already the largest one, so a larger --fit is no advice.
    path = write_svg(tmp_path, '<rect width="10" height="0.0001" fill="white"/>')
    with pytest.raises(FitError) as raised:
        target_grid(SvgTarget(path), SMALL, 2)
    assert str(raised.value) == (
        f"SVG {path} covers no cell: the drawing is too thin for the grid even filling it:"
        " draw thicker lines or use a smaller --square"
    )
    assert "--fit" not in str(raised.value)


def test_a_hairline_at_a_fit_of_n_may_take_a_larger_fit(tmp_path: Path) -> None:
    path = write_svg(tmp_path, '<rect width="10" height="0.01" fill="white"/>')
    with pytest.raises(FitError, match=r"covers no cell: use a --fit larger than 10, draw"):
        target_grid(SvgTarget(path, fit=10), SMALL, 2)


def test_a_drawing_larger_than_the_grid_and_one_moved_off_it_get_their_own_advice(
    tmp_path: Path,
) -> None:
    path = write_svg(tmp_path, '<rect width="4" height="4" fill="white"/>')
    with pytest.raises(FitError, match=r"past the grid .*: use a smaller --fit or a smaller"):
        target_grid(SvgTarget(path, fit=17), SMALL, 2)
    with pytest.raises(FitError, match=r"past the grid .*: use a smaller --offset$"):
        target_grid(SvgTarget(path, fit=4, offset=(9, 0)), SMALL, 2)
    # At the default fit only an offset can push a drawing off the grid.
    with pytest.raises(FitError, match=r": use a smaller --offset$"):
        target_grid(SvgTarget(path, offset=(0, 3)), SMALL, 2)


@pytest.mark.parametrize(
    ("body", "advice"),
    [
        (
            '<svg x="2" y="2" width="4" height="4"><rect width="2" height="2"/></svg>',
            "<svg> is not supported: remove the inner <svg> wrapper, or replace it with a <g>"
            ' (a transform="translate(x, y)" for its x and y, and its viewBox scale if it'
            " has one)",
        ),
        ('<text x="1" y="1">hi</text>', "<text> is not supported: convert the text to paths"),
        ('<use href="#a"/>', "<use> is not supported: replace it with a copy of what it"),
        ('<image href="a.png"/>', "<image> is not supported: remove it (a bitmap is a target"),
        ("<blink/>", "<blink> is not supported: remove it or convert it to paths"),
    ],
)
def test_unsupported_elements_say_what_to_do(body: str, advice: str) -> None:
    svg_text = f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">{body}</svg>'
    with pytest.raises(ShapeError) as raised:
        parse_svg(svg_text.encode(), "t.svg")
    assert str(raised.value).startswith(f"t.svg line 1: {advice}")
    assert str(raised.value).endswith(
        "; supported: a, circle, ellipse, g, line, path, polygon, polyline, rect"
    )


@pytest.mark.parametrize(
    ("order", "stroke_first"),
    [("normal", False), ("fill stroke", False), ("stroke", True), ("stroke fill markers", True)],
)
def test_paint_order_lays_the_stroke_over_or_under_the_fill(
    tmp_path: Path, order: str, stroke_first: bool
) -> None:
    # One unit a cell (corner marks at 0,0 and 19,15); a 12 x 8 white rect at 4,4 with a
    # grey stroke 4 wide: the stroke's band spans x 2..18, y 2..14 and its inner half
    # x 6..14, y 6..10 lies on the fill. Painted last it covers that half; painted first
    # (paint-order: stroke), the fill covers it.
    marks = '<rect width="1" height="1" fill="white"/><rect x="19" y="15" width="1" height="1"'
    body = (
        f'{marks} fill="white"/><g style="paint-order: {order}"><rect x="4" y="4" width="12"'
        ' height="8" fill="white" stroke="#808080" stroke-width="4"/></g>'
    )
    grid = target_grid(SvgTarget(write_svg(tmp_path, body), fit=20), SMALL, 3)
    expected = np.ones((16, 20), dtype=np.int64)
    expected[0, 0] = expected[15, 19] = 3
    expected[2:14, 2:18] = 2
    if stroke_first:
        expected[4:12, 4:16] = 3
    else:
        expected[6:10, 6:14] = 3
    np.testing.assert_array_equal(grid, expected)


def test_a_paint_order_that_is_not_one_is_refused(tmp_path: Path) -> None:
    body = '<rect width="4" height="4" fill="white" paint-order="stroke stroke"/>'
    with pytest.raises(ShapeError, match=r"<rect>: paint-order='stroke stroke'; use normal"):
        target_grid(SvgTarget(write_svg(tmp_path, body)), SMALL, 2)


@pytest.mark.parametrize(
    ("arc", "same_as"),
    [
        # SVG's implementation notes: a zero radius makes the arc a straight line ...
        ("M 4 4 A 0 0 0 0 1 16 14 L 4 14 Z", "M 4 4 L 16 14 L 4 14 Z"),
        ("M 4 4 a 3 0 0 0 1 12 10 L 4 14 Z", "M 4 4 l 12 10 L 4 14 Z"),
        # ... and radii too small to reach the end point are scaled up until they just do,
        # so any radii of one ratio give the half ellipse over the chord.
        ("M 4 8 A 1e-300 1e-300 0 0 0 12 8 Z", "M 4 8 A 4 4 0 0 0 12 8 Z"),
        ("M 4 8 A 1 0.5 0 0 0 12 8 Z", "M 4 8 A 4 2 0 0 0 12 8 Z"),
    ],
)
def test_out_of_range_arc_radii_follow_the_svg_notes(
    tmp_path: Path, arc: str, same_as: str
) -> None:
    def grid(path_data: str, name: str) -> np.ndarray:
        body = (
            '<rect width="1" height="1" fill="white"/><rect x="19" y="15" width="1" height="1"'
            f' fill="white"/><path d="{path_data}" fill="white"/>'
        )
        return target_grid(SvgTarget(write_svg(tmp_path, body, name), fit=20), SMALL, 2)

    expected = grid(same_as, "expected.svg")
    assert (expected == 2).sum() > 10  # the arc or line encloses a real area
    np.testing.assert_array_equal(grid(arc, "arc.svg"), expected)
