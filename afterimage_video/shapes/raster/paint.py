"""Painting a drawing's outlines onto the grid, within a bound on the work it takes.

:func:`paint_cells` lays the paints from the top one down over the canvas that
:mod:`afterimage_video.shapes.raster.raster` keeps, rasterising each only where nothing above
it covers the cells; before any of it, :func:`check_work` counts what the
rasterising would cost and refuses a drawing over the limit with the counts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.fit import SUPERSAMPLING, Placement
from afterimage_video.shapes.layer import Layer
from afterimage_video.shapes.raster.raster import Canvas, Outline, Window, cell_window, render_bytes

# The work of rasterising a drawing, in units of about 25 ns on this project's machine:
# - every cell under each shape's box (FreeType renders it, and it is classified);
# - fifty times over, each cell along the shape's outline, composited pixel by pixel;
# - FreeType's own cost where an outline is dense: it keeps each pixel row's touched
#   pixels in a sorted list and re-reads the outline for every band of rows that fits its
#   small pool, so a row touched n times costs about n squared; summed over rows.
# The limit grows with the grid, from about 3 s at the default 32 x 24 cells to about
# 20 s at 296 x 168 (3840 x 2160 px, m = 13) for the heaviest drawings accepted, and no
# further: a finer grid takes simpler drawings.
EDGE_WEIGHT = 50
BASE_WORK = 120_000_000
WORK_PER_CELL = 14_000
MOST_WORK = 820_000_000
# Each cell keeps its 64 fine pixels' uncovered shares (512 bytes): at most 256 MB.
MAX_GRID_CELLS = 500_000


def max_work(geometry: Geometry) -> int:
    """The most work a drawing may take on this grid (see EDGE_WEIGHT)."""
    return min(MOST_WORK, BASE_WORK + WORK_PER_CELL * geometry.columns * geometry.rows)


@dataclass(frozen=True)
class Work:
    """How much rasterising a drawing takes (see EDGE_WEIGHT)."""

    box_cells: int
    edge_cells: int
    dense_rows: int  # FreeType's sum over pixel rows of the touched pixels squared

    @property
    def total(self) -> int:
        return self.box_cells + EDGE_WEIGHT * self.edge_cells + self.dense_rows


def _group_work(
    outlines: Sequence[Outline], windows: Sequence[Window], placement: Placement
) -> tuple[int, int]:
    """(edge cells, dense rows) of outlines over their windows, computed all at once.

    Edge cells: how long each outline's edges are, in cells (curves by their control
    polygons, at least as long), at most its window's cells. Dense rows: for every
    fine pixel row of a window, the pixels the outline's edges touch in it (an edge
    rising dy rows and running dx columns touches about 1 + dx / dy a row; at most the
    row's width), squared, summed: FreeType's own cost where an outline is dense.
    """
    counts = [len(outline.edges) for outline in outlines]
    if not sum(counts):
        return 0, 0
    fine = placement.scale * SUPERSAMPLING
    rows = np.array([(w.r1 - w.r0) * SUPERSAMPLING for w in windows], dtype=np.int64)
    widths = np.array([(w.c1 - w.c0) * SUPERSAMPLING for w in windows], dtype=np.float64)
    tops = np.array([(placement.top - w.r0) * SUPERSAMPLING for w in windows], dtype=np.float64)
    cells = rows * widths / SUPERSAMPLING**2
    ends = np.concatenate([outline.edges for outline in outlines])
    owner = np.repeat(np.arange(len(outlines)), counts)
    lengths = np.bincount(owner, np.hypot(*(ends[:, 1] - ends[:, 0]).T), len(outlines))
    edge_cells = int(np.minimum(np.ceil(lengths * placement.scale), cells).sum())
    ys = (ends[:, :, 1] - placement.y0) * fine + tops[owner][:, None]
    dx = np.abs(ends[:, 1, 0] - ends[:, 0, 0]) * fine
    dy = np.abs(ys[:, 1] - ys[:, 0])
    low = np.clip(np.floor(ys.min(axis=1)), 0, rows[owner]).astype(np.int64)
    high = np.clip(np.ceil(ys.max(axis=1)), 0, rows[owner]).astype(np.int64)
    touched = np.where(dy > 0, 1.0 + dx / np.maximum(dy, 1.0), 0.0)  # a level edge: none
    span = int(rows.max()) + 1
    per_row = np.zeros(len(outlines) * span, dtype=np.float64)
    np.add.at(per_row, owner * span + low, touched)
    np.add.at(per_row, owner * span + high, -touched)
    touched_rows = np.cumsum(per_row.reshape(len(outlines), span)[:, :-1], axis=1)
    touched_rows = np.clip(touched_rows, 0.0, widths[:, None])
    return edge_cells, int(np.einsum("ij,ij->", touched_rows, touched_rows))


def paint_windows(
    paints: Sequence[tuple[Outline, int]], placement: Placement, geometry: Geometry
) -> list[Window | None]:
    """The cells each paint's box touches on the grid (None: none)."""
    windows: list[Window | None] = []
    for outline, _ in paints:
        box = outline.bounds
        windows.append(None if box is None else cell_window(box, placement, geometry))
    return windows


def raster_work(
    paints: Sequence[tuple[Outline, int]],
    placement: Placement,
    geometry: Geometry,
    windows: Sequence[Window | None] | None = None,
) -> Work:
    """The cells under the shapes' boxes and along their outlines, and FreeType's rows."""
    if windows is None:
        windows = paint_windows(paints, placement, geometry)
    placed = [
        (outline, window)
        for (outline, _), window in zip(paints, windows, strict=True)
        if window is not None
    ]
    box_cells = sum((w.r1 - w.r0) * (w.c1 - w.c0) for _, w in placed)
    edge_cells = dense = 0
    # In groups small enough that their rows take about a million numbers.
    rows = max((w.r1 - w.r0) * SUPERSAMPLING for _, w in placed) if placed else 1
    group = max(1, 1_000_000 // (rows + 1))
    for start in range(0, len(placed), group):
        outlines, group_windows = zip(*placed[start : start + group], strict=True)
        edges, rows_work = _group_work(outlines, group_windows, placement)
        edge_cells += edges
        dense += rows_work
    return Work(box_cells, edge_cells, dense)


def check_work(
    paints: Sequence[tuple[Outline, int]],
    placement: Placement,
    geometry: Geometry,
    what: str,
    windows: Sequence[Window | None] | None = None,
) -> None:
    """Refuse a drawing whose rasterising would take too long at this grid, saying why."""
    cells = geometry.columns * geometry.rows
    if cells > MAX_GRID_CELLS:
        message = (
            f"{what}: the grid has {geometry.columns} x {geometry.rows} = {cells:,} cells"
            f" ({geometry.width}x{geometry.height} px at square {geometry.square}), more than"
            f" the {MAX_GRID_CELLS:,} a drawing is rasterised on; use a larger --square"
        )
        raise ShapeError(message)
    work = raster_work(paints, placement, geometry, windows)
    most = max_work(geometry)
    if work.total <= most:
        return
    message = (
        f"{what}: too much to rasterise on a grid of {geometry.columns} x {geometry.rows}"
        f" cells: its {len(paints):,} shapes cover {work.box_cells:,} cells under their"
        f" boxes and run along {work.edge_cells:,} cells of outline (each counted"
        f" {EDGE_WEIGHT} times), and FreeType would meet {work.dense_rows:,} more in the rows"
        f" their edges crowd: {work.total:,} in all, where {most:,} is the most on this grid;"
        " use a larger --square (fewer cells), or fewer, smaller or simpler shapes"
    )
    raise ShapeError(message)


def paint_cells(
    paints: Sequence[tuple[Outline, int]],
    placement: Placement,
    geometry: Geometry,
    levels: int,
    background: int,
    what: str = "the drawing",
) -> Layer:
    """Outlines with their levels, first painted first, to a rank per cell (see module doc).

    The paints are laid from the top one down, each showing where nothing above
    it covers the canvas. A cell that a paint covers entirely takes what is left
    of it at once and is never rasterised again, and a paint is rasterised only
    over the part of its box not yet covered, so a stack of shapes costs little
    more than its edges.
    """
    windows = paint_windows(paints, placement, geometry)
    check_work(paints, placement, geometry, what, windows)
    rows, columns = geometry.shape
    canvas = Canvas.blank(rows, columns)
    area = np.zeros((levels + 1, rows, columns), dtype=np.float64)
    topmost = np.zeros((levels + 1, rows, columns), dtype=np.int64)
    for index in range(len(paints) - 1, -1, -1):
        outline, level = paints[index]
        window = windows[index]
        window = None if window is None else canvas.open_part(window)
        if window is None:
            continue
        visible = canvas.paint(render_bytes(outline, placement, window), window)
        cells = np.s_[window.r0 : window.r1, window.c0 : window.c1]
        area[level][cells] += visible
        first_seen = (visible > 0) & (topmost[level][cells] == 0)
        topmost[level][cells][first_seen] = index + 1
    area[background] += canvas.remaining
    # Areas compared in steps of 2**-16 of a cell; ties go to the paint highest up.
    score = np.rint(area * 2**16) * (len(paints) + 1) + topmost
    ranks = (np.argmax(score[1:], axis=0) + 1).astype(np.int64)
    return Layer(ranks=ranks, drawn=(1.0 - canvas.remaining) >= 0.5 - 1e-9)
