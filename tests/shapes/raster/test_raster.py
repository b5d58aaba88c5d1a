"""Compositing by cells equals compositing pixel by pixel.

:func:`paint.paint_cells` takes a cell that a paint covers entirely at once and
rasterises a paint only where the canvas is still open; here it is compared, on
random overlapping drawings, with the plain way: every paint over its whole
box, every fine pixel's uncovered share multiplied down the stack.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fontTools.pens.freetypePen import FreeTypePen
from fontTools.pens.recordingPen import replayRecording
from hypothesis import given, settings
from hypothesis import strategies as st
from shapes_helpers import SMALL

from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import SUPERSAMPLING, Placement, place_drawing
from afterimage_video.shapes.layer import Layer
from afterimage_video.shapes.raster.paint import max_work, paint_cells, raster_work
from afterimage_video.shapes.raster.raster import (
    Outline,
    Window,
    _ft_render,
    _window_transform,
    cell_window,
    classify_cells,
    render_outline,
    union_bounds,
)
from afterimage_video.shapes.svg.drawing import parse_svg
from afterimage_video.shapes.target import SvgTarget, target_layer


def pixel_by_pixel(
    paints: list[tuple[Outline, int]],
    placement: Placement,
    geometry: Geometry,
    levels: int,
    background: int,
) -> Layer:
    """The definition: from the top paint down, each shows where nothing above covers."""
    rows, columns = geometry.shape
    s = SUPERSAMPLING
    uncovered = np.ones((rows * s, columns * s))
    area = np.zeros((levels + 1, rows, columns))
    topmost = np.zeros((levels + 1, rows, columns), dtype=np.int64)

    def cell_sums(fine: np.ndarray) -> np.ndarray:
        return fine.reshape(fine.shape[0] // s, s, fine.shape[1] // s, s).sum(axis=(1, 3)) / s**2

    for index in range(len(paints) - 1, -1, -1):
        outline, level = paints[index]
        window = (
            None if outline.bounds is None else cell_window(outline.bounds, placement, geometry)
        )
        if window is None:
            continue
        coverage = render_outline(outline, placement, window)
        below = uncovered[window.r0 * s : window.r1 * s, window.c0 * s : window.c1 * s]
        visible = cell_sums(coverage * below)
        below *= 1.0 - coverage
        cells = np.s_[window.r0 : window.r1, window.c0 : window.c1]
        area[level][cells] += visible
        first_seen = (visible > 0) & (topmost[level][cells] == 0)
        topmost[level][cells][first_seen] = index + 1
    canvas = cell_sums(uncovered)
    area[background] += canvas
    score = np.rint(area * 2**16) * (len(paints) + 1) + topmost
    ranks = (np.argmax(score[1:], axis=0) + 1).astype(np.int64)
    return Layer(ranks=ranks, drawn=(1.0 - canvas) >= 0.5 - 1e-9)


COORDINATE = st.integers(0, 80).map(lambda k: k / 4)  # quarter cells at fit 20
FILLS = ["black", "#808080", "white"]


@st.composite
def shapes(draw: st.DrawFn) -> str:
    fill = draw(st.sampled_from(FILLS))
    kind = draw(st.sampled_from(["rect", "circle", "triangle", "ring", "stroke"]))
    x, y = draw(COORDINATE), draw(COORDINATE) * 0.8
    size = draw(st.integers(1, 48).map(lambda k: k / 4))
    if kind == "rect":
        return f'<rect x="{x}" y="{y}" width="{size}" height="{size / 2}" fill="{fill}"/>'
    if kind == "circle":
        return f'<circle cx="{x}" cy="{y}" r="{size / 2}" fill="{fill}"/>'
    if kind == "triangle":
        return f'<polygon points="{x},{y} {x + size},{y} {x},{y + size}" fill="{fill}"/>'
    if kind == "ring":
        inner = size / 4
        return (
            f'<path fill-rule="evenodd" fill="{fill}" d="M {x} {y} h {size} v {size} h -{size} z'
            f' M {x + inner} {y + inner} h {inner} v {inner} h -{inner} z"/>'
        )
    width = draw(st.sampled_from([0.3, 1, 2.5]))
    return (
        f'<polyline points="{x},{y} {x + size},{y + 1} {x},{y + size}" fill="none"'
        f' stroke="{fill}" stroke-width="{width}" stroke-linejoin="round"/>'
    )


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(st.lists(shapes(), min_size=1, max_size=12), st.sampled_from([2, 3]), st.integers(1, 2))
def test_cells_at_once_equal_pixel_by_pixel(body: list[str], levels: int, background: int) -> None:
    text = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">' + "".join(body) + "</svg>"
    drawing = parse_svg(text.encode(), "t.svg")
    paints = [
        (paint.outline, 1 + round(paint.lightness * (levels - 1))) for paint in drawing.paints
    ]
    bounds = union_bounds(outline.bounds for outline, _ in paints)
    if bounds is None:
        return
    placement = place_drawing((0.0, 0.0, 20.0, 16.0), SMALL, 20, (0, 0), "t")
    got = paint_cells(paints, placement, SMALL, levels, background)
    expected = pixel_by_pixel(paints, placement, SMALL, levels, background)
    np.testing.assert_array_equal(got.ranks, expected.ranks)
    np.testing.assert_array_equal(got.drawn, expected.drawn)


def test_classify_cells_by_their_fine_pixels() -> None:
    s = SUPERSAMPLING
    fine = np.zeros((2 * s, 3 * s), dtype=np.uint8)
    fine[:s, :s] = 255  # cell (0, 0) full
    fine[:s, s : 2 * s] = 255
    fine[3, s + 5] = 254  # cell (0, 1) one pixel short of full
    fine[s + 7, 2 * s] = 1  # cell (1, 2) one pixel touched
    full, empty = classify_cells(fine, 2, 3)
    assert full.tolist() == [[True, False, False], [False, False, False]]
    assert empty.tolist() == [[False, False, True], [True, True, False]]


# ---------------------------------------------------------------- FreeType, and its limits


def test_the_numpy_conversion_renders_what_freetypepen_renders() -> None:
    # Curves, several contours, both fill rules, a transform that is not a whole pixel.
    text = (
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 16">'
        '<path d="M 1 1 C 5 0 9 7 4 9 Q 2 12 1 8 Z M 12 2 h 5 v 5 h -5 z m 1 1 v 3 h 3 v -3 z"'
        ' fill-rule="evenodd"/><circle cx="14.3" cy="11.7" r="3.21"/></svg>'
    )
    placement = place_drawing((0.0, 0.0, 20.0, 16.0), SMALL, 19, (0, 0), "t")
    window = Window(1, 15, 2, 18)
    for paint in parse_svg(text.encode(), "t.svg").paints:
        outline = paint.outline
        pen = FreeTypePen(None)
        replayRecording(list(outline.ops), pen)
        width, height = (window.c1 - window.c0) * SUPERSAMPLING, (window.r1 - window.r0) * 8
        transform = _window_transform(placement, window)
        expected, _ = pen.buffer(width, height, transform, evenOdd=outline.even_odd)
        got = _ft_render(outline.ops, width, height, transform, outline.even_odd)
        assert got.tobytes() == expected


def test_a_long_nearly_diagonal_edge_is_drawn_where_freetype_overflows() -> None:
    # FreeType 2.13 reports a "raster overflow" for this triangle in a 1312-pixel bitmap;
    # the window is then drawn in parts. Its area: half of 164 x 164 cells, less a sliver.
    geometry = Geometry(2132, 2132, 13)  # 164 x 164 cells
    placement = place_drawing((0.0, 0.0, 1000.0, 1000.0), geometry, 164, (0, 0), "t")
    outline = Outline(
        (
            ("moveTo", ((0.857, 0.0),)),
            ("lineTo", ((1000.0, 999.0),)),
            ("lineTo", ((141.0, 1000.0),)),
            ("closePath", ()),
        ),
        "triangle",
    )
    coverage = render_outline(outline, placement, Window(0, 164, 0, 164))
    area = (
        0.5
        * abs((1000 - 0.857) * (1000 - 0.0) - (141.0 - 0.857) * (999.0 - 0.0))
        * placement.scale**2
    )
    assert float(coverage.sum()) / SUPERSAMPLING**2 == pytest.approx(area, rel=1e-3)


def teeth(count: int) -> str:
    """One polygon of `count` near-vertical teeth across the drawing: FreeType's worst case."""
    points = " ".join(f"{i * 1000 / count:.3f},{0 if i % 2 else 1000}" for i in range(count))
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 1000 1000">'
        f'<polygon points="{points}" fill="white"/></svg>'
    )


def test_dense_rows_count_the_pixels_each_row_touches_squared() -> None:
    # n vertical teeth over a window of R pixel rows touch n pixels a row (and the teeth's
    # 1000 / n-unit runs add dx / dy = 1/(n / 8 cells) ... less than one): about R n^2.
    drawing = parse_svg(teeth(200).encode(), "t.svg")
    outline = drawing.paints[0].outline
    geometry = Geometry(1300, 1300, 13)  # 100 x 100 cells
    placement = place_drawing(outline.bounds or (0, 0, 1, 1), geometry, 100, (0, 0), "t")
    window = Window(0, 100, 0, 100)
    rows = 100 * SUPERSAMPLING
    work = raster_work([(outline, 1)], placement, geometry)
    assert rows * 200**2 <= work.dense_rows <= rows * 203**2
    assert work.box_cells == 100 * 100
    assert work.edge_cells == 100 * 100  # 200 edges of 100 cells: at most the box's cells
    del window


def test_too_much_work_for_the_grid_is_refused_saying_why(tmp_path: Path) -> None:
    path = tmp_path / "teeth.svg"
    path.write_text(teeth(2000), encoding="utf-8")
    geometry = Geometry(3840, 2160, 13)
    with pytest.raises(ShapeError) as raised:
        target_layer(SvgTarget(path), geometry, 2)
    message = str(raised.value)
    assert message.startswith(f"SVG {path}: too much to rasterise on a grid of 296 x 168 cells:")
    assert f"where {max_work(geometry):,} is the most on this grid; use a larger --square" in (
        message
    )
    # The same drawing on the default grid is drawn.
    assert target_layer(SvgTarget(path), Geometry(), 2).drawn.any()


def test_the_work_limit_grows_with_the_grid_up_to_a_ceiling() -> None:
    small, large = max_work(Geometry()), max_work(Geometry(3840, 2160, 13))
    assert small < large <= max_work(Geometry(3840, 2160, 6))
    assert max_work(Geometry(3840, 2160, 6)) == max_work(Geometry(3840, 2160, 7))


def test_a_grid_of_too_many_cells_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "one.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 4 4">'
        '<rect width="2" height="2" fill="white"/></svg>',
        encoding="utf-8",
    )
    with pytest.raises(ShapeError, match=r"the grid has 960 x 540 = 518,400 cells .* more than"):
        target_layer(SvgTarget(path), Geometry(3840, 2160, 4), 2)
