"""Intensity grids to pixel images: cells upscaled, trigger blurred, crosshair on top.

Greys are 8-bit values round(intensity x 255). The blur is the n x n box mean
of Section 2.2 computed on those 8-bit values in exact integer arithmetic, so
the grey at a cell centre (m >= n) is exactly the cell's grey.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB, Grey, Grid, Intensities, Mask
from afterimage_video.errors import InputError
from afterimage_video.grid import Geometry

GREEN = (0, 255, 0)
BLACK = (0, 0, 0)
# The paper's trigger blur n (Section 2.2): the n x n box mean.
DEFAULT_BLUR = 13


@dataclass(frozen=True)
class Crosshair:
    """Section 2.1: green 1-px hairlines crossing at the centre, framed by thick black edges."""

    hairline_length: int = 40
    edge: int = 3  # black pixels on each side of a hairline, and beyond its ends
    hairline_colour: tuple[int, int, int] = GREEN
    edge_colour: tuple[int, int, int] = BLACK

    def __post_init__(self) -> None:
        if self.hairline_length < 1 or self.edge < 0:
            message = (
                f"crosshair hairline length {self.hairline_length} must be >= 1 and edge"
                f" {self.edge} >= 0"
            )
            raise InputError(message)


def check_blur(blur: int, square: int) -> None:
    if blur < 1:
        message = f"blur {blur} must be at least 1 (1 leaves the trigger image sharp)"
        raise InputError(message)
    if blur > square:
        message = (
            f"blur {blur} is larger than square {square}: Section 2.2 needs m >= n,"
            " or the cell centres lose their grey"
        )
        raise InputError(message)


def to_greys(intensities: Intensities) -> Grey:
    """round(intensity x 255) with halves rounded up, as the rule-set tables mean it."""
    values = np.asarray(intensities)
    if values.ndim == 0:
        return np.floor(values * 255 + 0.5).astype(np.uint8)
    # floor(x * 255 + 0.5) in one array, not three: a 4K percept is 66 MB a copy.
    scaled = np.multiply(values, 255)
    scaled += 0.5
    np.floor(scaled, out=scaled)
    return scaled.astype(np.uint8)


def cells_to_pixels(cells: Grey, geometry: Geometry) -> Grey:
    """Each cell becomes an m x m block; the grid is cut to the image at its origin."""
    m = geometry.square
    blocks = np.repeat(np.repeat(cells, m, axis=0), m, axis=1)
    x0, y0 = geometry.origin
    return np.ascontiguousarray(blocks[-y0 : -y0 + geometry.height, -x0 : -x0 + geometry.width])


def box_blur(grey: Grey, n: int) -> Grey:
    """Section 2.2's n x n mean, pixels outside taking the nearest edge pixel's value.

    The window of pixel x runs from x - floor(n/2) to x - floor(n/2) + n - 1, as in
    the paper's formula. Sums are exact integers; the mean is rounded half up.
    """
    if n == 1:
        return grey.copy()
    sums = window_sums(grey, n)
    area = n * n
    sums *= 2
    sums += area
    sums //= 2 * area
    return sums.astype(np.uint8)


def window_sums(values: np.ndarray[Any, Any], n: int) -> np.ndarray[Any, Any]:
    """The sum over each pixel's n x n blur window (int32), edges padded as box_blur pads them.

    Of a 0/1 mask, the count of mask pixels in each window: the calibration page
    blends two greys by these counts into exactly the blurred image box_blur makes.
    """
    before, after = n // 2, n - 1 - n // 2
    # int32 holds any sum here (at most 255 x n x n, or 255 x a column's length
    # in the running totals) at half the memory of int64: a 4K image stays cheap.
    padded = np.pad(values, ((before, after), (before, after)), mode="edge").astype(np.int32)
    return _window_sums(_window_sums(padded, n, axis=0), n, axis=1)


def _window_sums(values: np.ndarray[Any, Any], n: int, axis: int) -> np.ndarray[Any, Any]:
    """Sums of n consecutive values along an axis, by differences of a running total."""
    total = np.moveaxis(np.cumsum(values, axis=axis, dtype=np.int32), axis, 0)
    sums = total[n - 1 :].copy()  # window i ends at i + n - 1 ...
    sums[1:] -= total[: len(total) - n]  # ... and starts after the total at i - 1
    return np.moveaxis(sums, 0, axis)


MEAN_TABLE_AREA = 64 * 64  # blur windows up to this area get their means from a table


def _cell_windows(length: int, start: int, m: int, n: int) -> tuple[Any, Any, Any, Any]:
    """For each pixel along one axis, the (at most two) cells its blur window covers and how
    many of its n pixels lie in each: (first cell, its count, last cell, its count).

    Pixel p lies in cell (p - start) // m (`start` <= 0: the grid's origin);
    window pixels outside the image take the nearest edge pixel's place, as
    box_blur pads. With n <= m a window spans at most two cells.
    """
    before = n // 2
    window = np.arange(length)[:, np.newaxis] + np.arange(-before, n - before)
    cells = (np.clip(window, 0, length - 1) - start) // m
    first, last = cells[:, 0], cells[:, -1]
    count = (cells == first[:, np.newaxis]).sum(axis=1).astype(np.int32)
    return first, count, last, n - count


def _distinct_windows(length: int, start: int, m: int, n: int) -> tuple[Any, ...]:
    """:func:`_cell_windows` for the distinct windows alone, and which of them each pixel's is.

    Windows inside one cell are the same for every pixel of the cell whose
    window does not reach the next, and equal windows are neighbours, so they
    are found by where a window differs from the one before.
    """
    first, count, last, rest = _cell_windows(length, start, m, n)
    differs = np.ones(length, dtype=bool)
    differs[1:] = (first[1:] != first[:-1]) | (count[1:] != count[:-1]) | (last[1:] != last[:-1])
    which = np.cumsum(differs) - 1
    return first[differs], count[differs], last[differs], rest[differs], which


def blurred_cells(cells: Grey, geometry: Geometry, n: int) -> Grey:
    """box_blur(cells_to_pixels(cells, geometry), n), computed from the cells themselves.

    A pixel's window covers at most two cells each way (n <= m), so its sum
    is the cells' greys times how many of its pixels fall in each: the
    columns' sums first, on one column a cell, then the rows'. Only the
    distinct windows are summed (a row of pixels whose windows lie in one
    cell row is the same row): some half of the rows and of the columns at the
    paper's 25 px and blur 13. The mean is then looked up, rounded half up as
    box_blur rounds, and the distinct rows and columns are laid out on the image.
    The same integers as box_blur's, in a few passes instead of a dozen.
    """
    if n == 1:
        return cells_to_pixels(cells, geometry)
    area = n * n
    # int32 holds the sums (at most 255 n^2) up to n = 2902; beyond, int64.
    kind = np.int32 if 255 * area < 2**31 else np.int64
    x0, y0 = geometry.origin
    m = geometry.square
    top, top_count, bottom, bottom_count, row_of = _distinct_windows(geometry.height, y0, m, n)
    values = cells.astype(kind)
    columns = values[top] * top_count[:, np.newaxis] + values[bottom] * bottom_count[:, np.newaxis]
    left, left_count, right, right_count, column_of = _distinct_windows(geometry.width, x0, m, n)
    sums = np.take(columns, left, axis=1)
    sums *= left_count
    more = np.take(columns, right, axis=1)
    more *= right_count
    sums += more
    if area <= MEAN_TABLE_AREA:  # every mean looked up: one pass, not three
        means = ((2 * np.arange(255 * area + 1) + area) // (2 * area)).astype(np.uint8)
        distinct: Grey = means[sums]
    else:
        sums *= 2
        sums += area
        sums //= 2 * area
        distinct = sums.astype(np.uint8)
    blurred: Grey = np.take(np.take(distinct, column_of, axis=1), row_of, axis=0)
    return blurred


def grey_to_rgb(grey: Grey) -> RGB:
    # Stacking three views writes each pixel's bytes in one pass, twice as fast as repeat.
    return np.stack((grey, grey, grey), axis=-1)


def draw_crosshair(image: RGB, crosshair: Crosshair) -> RGB:
    """A copy of the image with the crosshair at the centre pixel (width // 2, height // 2)."""
    return paint_crosshair(image.copy(), crosshair)


Region = tuple[slice, slice]


def crosshair_regions(
    height: int, width: int, crosshair: Crosshair
) -> tuple[tuple[Region, tuple[int, int, int]], ...]:
    """The crosshair's rectangles on an image of this size, each with its colour, in the
    order they are drawn: the black frames of both bars, then the hairlines over them."""
    cx, cy = width // 2, height // 2
    start = -(crosshair.hairline_length // 2)
    stop = start + crosshair.hairline_length  # one past the hairline's last pixel
    e = crosshair.edge
    frames = (
        (cy - e, cy + e + 1, cx + start - e, cx + stop + e),  # horizontal bar
        (cy + start - e, cy + stop + e, cx - e, cx + e + 1),  # vertical bar
    )
    hairlines = (
        (cy, cy + 1, cx + start, cx + stop),
        (cy + start, cy + stop, cx, cx + 1),
    )

    def region(top: int, bottom: int, left: int, right: int) -> Region:
        return slice(max(top, 0), max(bottom, 0)), slice(max(left, 0), max(right, 0))

    return tuple((region(*box), crosshair.edge_colour) for box in frames) + tuple(
        (region(*box), crosshair.hairline_colour) for box in hairlines
    )


def paint_crosshair(out: RGB, crosshair: Crosshair) -> RGB:
    """The crosshair drawn into `out` itself (an image of one's own), which is returned."""
    height, width = out.shape[:2]
    for region, colour in crosshair_regions(height, width, crosshair):
        out[region] = colour
    return out


def crosshair_pixels(height: int, width: int, crosshair: Crosshair) -> Mask:
    """True where the crosshair is drawn on an image of this size."""
    mask = np.zeros((height, width), dtype=bool)
    for region, _ in crosshair_regions(height, width, crosshair):
        mask[region] = True
    return mask


def grey_but_the_crosshair(image: RGB, crosshair: Crosshair) -> bool:
    """Whether every pixel but the crosshair's (green) is grey: a grey render's image."""
    red = image[..., 0]
    grey = (red == image[..., 1]) & (red == image[..., 2])
    height, width = grey.shape
    for region, _ in crosshair_regions(height, width, crosshair):
        grey[region] = True
    return bool(grey.all())


def bias_image(bias: Intensities, geometry: Geometry, crosshair: Crosshair) -> RGB:
    grey = cells_to_pixels(to_greys(bias), geometry)
    return draw_crosshair(grey_to_rgb(grey), crosshair)


def trigger_image(trigger: Intensities, geometry: Geometry, blur: int, crosshair: Crosshair) -> RGB:
    grey = blurred_cells(to_greys(trigger), geometry, blur)
    return draw_crosshair(grey_to_rgb(grey), crosshair)


def target_image(ranks: Grid, levels: int, geometry: Geometry) -> RGB:
    """The target pattern as the paper's figures show it: rank r as grey (r - 1)/(|A| - 1)."""
    grey = to_greys((ranks - 1) / (levels - 1))
    return grey_to_rgb(cells_to_pixels(grey, geometry))
