"""Bitmaps to target grids: greys resampled to the cells by area average, then quantised.

The image (PNG, JPEG, GIF, BMP, TIFF or WebP; its first frame, turned upright as its
EXIF orientation says) is scaled to
its place on the grid like any drawing (see :mod:`fit`), keeping its pixels'
proportions. Each cell's lightness is the mean over its area of the pixels'
lightness (Rec. 709 luma of the stored sRGB values, see :mod:`lightness`),
transparent pixels and the part of a cell outside the image counting as the
background level's grey. The mean then picks a level: the nearest one, or by
thresholds. Cells outside the image keep the background level; a cell is
`drawn` where opaque pixels cover at least half of it. Unless given, the
background level continues the picture's edge (:func:`picture_background`).
"""

from __future__ import annotations

import io
import struct
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from PIL import ExifTags, Image, ImageOps, UnidentifiedImageError

from afterimage_video.arrays import Floats, Mask
from afterimage_video.errors import ShapeError
from afterimage_video.grid import Geometry
from afterimage_video.shapes.bitmap.pngdata import truncation
from afterimage_video.shapes.fit import Offset, place_drawing
from afterimage_video.shapes.layer import Layer
from afterimage_video.shapes.lightness import (
    free_background,
    level_lightness,
    nearest_levels,
    pixel_lightness,
    threshold_levels,
)
from afterimage_video.sourcefile import read_limited

# The pixel count is what is limited (width x height), whatever the shape: at most
# 4096 x 4096 pixels' worth, decoded and read in bands of rows (about 250 MB at most).
MAX_PIXELS = 4096 * 4096
# An uncompressed 16-bit RGBA image of MAX_PIXELS is 128 MiB; no image file needs more.
MAX_IMAGE_BYTES = 256 * 1024 * 1024
FORMATS = ("PNG", "JPEG", "GIF", "BMP", "TIFF", "WEBP")
BAND_ROWS = 256


@dataclass(frozen=True)
class Picture:
    """An image's pixels as stored: (height, width, 4) 8-bit RGBA, or (height, width) 16-bit
    grey; read as lightness and opacity in [0, 1] a band of rows at a time."""

    name: str
    pixels: np.ndarray[Any, np.dtype[np.uint8 | np.uint16]]

    @property
    def shape(self) -> tuple[int, int]:
        height, width = self.pixels.shape[:2]
        return height, width

    def band(self, start: int, stop: int) -> tuple[Floats, Floats]:
        """(lightness, alpha) of rows start..stop, each (rows, width)."""
        rows = self.pixels[start:stop]
        if rows.ndim == 2:  # 16-bit grey, opaque
            grey = rows.astype(np.float64) / 65535.0
            return grey, np.ones_like(grey)
        rgba = rows.astype(np.float64) / 255.0
        return pixel_lightness(rgba[..., :3]), rgba[..., 3]


def picture_from_image(image: Image.Image, name: str) -> Picture:
    """Pillow's image to its pixels; 16-bit greys keep their full range."""
    if image.mode.startswith("I;16"):
        return Picture(name, np.asarray(image, dtype=np.uint16))
    if image.mode in ("I", "F"):
        message = f"{name}: pixel mode {image.mode} (32-bit) is not supported; save 8 or 16 bit"
        raise ShapeError(message)
    rgba = image if image.mode == "RGBA" else image.convert("RGBA")
    return Picture(name, np.asarray(rgba, dtype=np.uint8))


def _orientation(image: Image.Image) -> int:
    """The EXIF orientation, 1 for upright; EXIF data that cannot be read leaves the pixels as
    they are stored, as most viewers do."""
    try:
        return int(image.getexif().get(ExifTags.Base.Orientation, 1))
    except (SyntaxError, ValueError, TypeError, OSError, struct.error):
        return 1


def _check_complete(data: bytes, path: Path) -> None:
    """Refuse a PNG whose pixel data ends early, which Pillow would draw with black rows."""
    held = truncation(data)
    if held is not None:
        message = (
            f"{path}: truncated: its pixel data ends after {held}; the file is incomplete"
            " (save or download it again)"
        )
        raise ShapeError(message)


def read_picture(path: Path) -> Picture:
    """Open an image, refusing one whose pixel count is over MAX_PIXELS before decoding it."""
    data = read_limited(path, MAX_IMAGE_BYTES, "image")
    try:
        with warnings.catch_warnings():
            # Pillow warns of damaged metadata (TIFF tags, EXIF) that it skips, in lines naming
            # its own source: the pixels decide, read or refused with the reason.
            warnings.simplefilter("ignore")
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(data), formats=FORMATS) as image:
                width, height = image.size
                if width * height > MAX_PIXELS:
                    message = (
                        f"{path}: {width} x {height} pixels is more than the {MAX_PIXELS:,}"
                        " allowed; scale the image down"
                    )
                    raise ShapeError(message)
                _check_complete(data, path)
                image.load()
                # A camera's JPEG stores its pixels sideways and says how to turn them: drawn
                # as every viewer shows it, not as stored (and not copied when upright).
                turned = _orientation(image) not in (0, 1)
                upright = ImageOps.exif_transpose(image) if turned else image
                return picture_from_image(upright, str(path))
    except UnidentifiedImageError:
        message = f"{path}: not an image in one of the formats {', '.join(FORMATS)}"
        raise ShapeError(message) from None
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        message = f"{path}: too many pixels (more than {MAX_PIXELS:,}); scale the image down"
        raise ShapeError(message) from None
    except (OSError, ValueError, SyntaxError) as error:
        message = f"{path}: cannot read the image: {error}"
        raise ShapeError(message) from None


def area_weights(first: int, scale: float, pixels: int, cells: int) -> Floats:
    """(cells, pixels): the fraction of each cell that each pixel covers along one axis.

    Pixel p spans cell coordinates first + p * scale .. first + (p + 1) * scale.
    """
    cell_start = np.arange(cells, dtype=np.float64)[:, None]
    pixel_start = first + np.arange(pixels, dtype=np.float64)[None, :] * scale
    overlap = np.minimum(cell_start + 1, pixel_start + scale) - np.maximum(cell_start, pixel_start)
    return np.asarray(np.clip(overlap, 0.0, None), dtype=np.float64)


@dataclass(frozen=True)
class PictureCells:
    """A picture resampled to the cells by area average: per cell the share its opaque
    pixels cover and their lightness times that share; `inside` where the picture's box
    reaches."""

    opaque: Floats
    ink: Floats
    inside: Mask


def picture_cells(
    picture: Picture, geometry: Geometry, fit: int | None, offset: Offset
) -> PictureCells:
    """The picture placed on the grid (see :mod:`fit`) and averaged over every cell."""
    height, width = picture.shape
    placement = place_drawing((0.0, 0.0, width, height), geometry, fit, offset, picture.name)
    rows, columns = geometry.shape
    across = area_weights(placement.left, placement.scale, width, columns)
    down = area_weights(placement.top, placement.scale, height, rows)
    opaque = np.zeros((rows, columns), dtype=np.float64)
    ink = np.zeros((rows, columns), dtype=np.float64)
    # Band by band, so that no float copy of the whole image is ever made.
    for start in range(0, height, BAND_ROWS):
        stop = min(start + BAND_ROWS, height)
        lightness, alpha = picture.band(start, stop)
        weights = down[:, start:stop]
        opaque += weights @ alpha @ across.T
        ink += weights @ (alpha * lightness) @ across.T
    inside = (down.sum(axis=1)[:, None] > 0) & (across.sum(axis=1)[None, :] > 0)
    return PictureCells(opaque=opaque, ink=ink, inside=inside)


def cell_levels(
    cells: PictureCells, levels: int, background: int, thresholds: Sequence[float] | None
) -> Layer:
    """The picture's level per cell (see module doc)."""
    mean = cells.ink + (1.0 - cells.opaque) * level_lightness(background, levels)
    if thresholds is None:
        chosen = nearest_levels(mean, levels)
    else:
        chosen = threshold_levels(mean, thresholds)
    ranks = np.where(cells.inside, chosen, background).astype(np.int64)
    return Layer(ranks=ranks, drawn=_mostly_opaque(cells))


def _mostly_opaque(cells: PictureCells) -> Mask:
    return np.asarray(cells.opaque >= 0.5 - 1e-9)


def box_edge(inside: Mask) -> Mask:
    """The cells on the border of the picture's box."""
    interior = np.zeros_like(inside)
    interior[1:-1, 1:-1] = (
        inside[1:-1, 1:-1]
        & inside[:-2, 1:-1]
        & inside[2:, 1:-1]
        & inside[1:-1, :-2]
        & inside[1:-1, 2:]
    )
    return np.asarray(inside & ~interior)


def picture_background(
    cells: PictureCells, levels: int, order: Sequence[int], thresholds: Sequence[float] | None
) -> int:
    """The default background: the grid continues the picture's edge, so that its box does
    not show (a scan on white paper lies on white's level); a picture whose edge is mostly
    transparent lies, like an SVG, on the best level its opaque cells do not take."""
    ranks = cell_levels(cells, levels, order[0], thresholds).ranks
    edge = box_edge(cells.inside)
    opaque = _mostly_opaque(cells)
    if 2 * int((edge & opaque).sum()) >= int(edge.sum()):
        edge_levels = ranks[edge & opaque].tolist()
        # The most common level of the edge; on a tie, the better background.
        return max(order, key=lambda level: (edge_levels.count(level), -order.index(level)))
    return free_background(order, set(np.unique(ranks[opaque]).tolist()))
