"""The stills' RGB to the video's YUV and back: limited-range BT.709, 4:2:0 chroma.

Computed here rather than by a scaler so that the one conversion is written
down, both ways: the MP4 writer codes what :func:`to_yuv420p` gives, and
checks decoded pictures with :func:`decoded_rgb_at`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB, Grey
from afterimage_video.output.codec.colour import KB, KR, ycbcr_band, ycbcr_planes

# Greys map to limited-range luma with no chroma, whatever matrix a player assumes (the
# BT.709 weights KR and KB are colour.py's); the sRGB transfer tag says the values mean
# what the stills' do.
YUV_BAND_ROWS = 64  # even, so that every band holds whole 2 x 2 chroma blocks


def to_yuv420p(image: RGB) -> bytes:
    """The stills' RGB as limited-range BT.709 4:2:0 planes, rounded half up.

    Computed here rather than by a scaler so that the one conversion is written
    down: luma per pixel, chroma from the mean of each 2 x 2 block (even sizes).
    Bands of rows keep the float work small even at 4K.
    """
    height = image.shape[0]
    bands = [_yuv_rows(image[top : top + YUV_BAND_ROWS]) for top in range(0, height, YUV_BAND_ROWS)]
    return b"".join(b"".join(band[plane] for band in bands) for plane in range(3))


@lru_cache(maxsize=1)
def grey_luma() -> Grey:
    """Each grey's luma, by the same conversion as every other pixel's (two rows of 2 x 2
    blocks, one block a grey)."""
    strip = np.repeat(np.repeat(np.arange(256, dtype=np.uint8), 2)[np.newaxis], 2, axis=0)
    luma = np.frombuffer(_yuv_band(np.repeat(strip[..., np.newaxis], 3, axis=2))[0], np.uint8)
    return luma[::2].copy()


NEUTRAL_CHROMA = 128  # a grey has no colour: Cb = Cr = 128, whatever matrix is assumed


def _yuv_rows(rows: RGB) -> tuple[bytes, bytes, bytes]:
    """A band's planes; a band of greys only (all but the crosshair's) by looking its luma up.

    The images are greys but for the crosshair's green, so nearly every band
    takes the lookup, which gives what the arithmetic gives (a test holds them
    equal) in a fraction of its time at 4K.
    """
    red = rows[..., 0]
    if not ((rows[..., 1] == red).all() and (rows[..., 2] == red).all()):
        return _yuv_band(rows)
    height, width = red.shape
    chroma = bytes([NEUTRAL_CHROMA]) * (height // 2 * (width // 2))
    return grey_luma()[red].tobytes(), chroma, chroma


def _yuv_band(rows: RGB) -> tuple[bytes, bytes, bytes]:
    """The arithmetic: :mod:`afterimage_video.output.codec.colour`'s conversion, which every
    YUV writer shares, at 8 bits and 4:2:0."""
    return ycbcr_band(rows, 8, "420")


MACROBLOCK = 16


def macroblock_padding(width: int, height: int) -> tuple[int, int]:
    """Columns and rows that make the size whole macroblocks."""
    return -width % MACROBLOCK, -height % MACROBLOCK


def padded_yuv420p(image: RGB) -> bytes:
    """The image as yuv420p planes grown to whole macroblocks by repeating their edges.

    x264 would pad it the same way; padded here, every coded row and column is
    written down in one place with the colour conversion, and the stream's
    cropping hides the padding from players.
    """
    height, width = image.shape[:2]
    right, bottom = macroblock_padding(width, height)
    planes = np.frombuffer(to_yuv420p(image), dtype=np.uint8)
    luma = planes[: width * height].reshape(height, width)
    chroma = planes[width * height :].reshape(2, height // 2, width // 2)
    luma = np.pad(luma, ((0, bottom), (0, right)), mode="edge")
    chroma = np.pad(chroma, ((0, 0), (0, bottom // 2), (0, right // 2)), mode="edge")
    return luma.tobytes() + chroma.tobytes()


def padded_yuv444p(image: RGB) -> bytes:
    """The image as yuv444p planes (chroma at full resolution) grown to whole macroblocks by
    repeating their edges, as :func:`padded_yuv420p` grows its 4:2:0 planes."""
    height, width = image.shape[:2]
    right, bottom = macroblock_padding(width, height)
    planes = np.frombuffer(ycbcr_planes(image, 8, "444"), dtype=np.uint8).reshape(3, height, width)
    return np.pad(planes, ((0, 0), (0, bottom), (0, right)), mode="edge").tobytes()


def decoded_rgb_at(
    frame: bytes, size: tuple[int, int], ys: Any, xs: Any, layout: str = "420"
) -> Any:
    """A decoded yuv420p frame at some pixels, as the exact (unrounded) RGB a player computes.

    The inverse of :func:`to_yuv420p`: limited range, BT.709. A player rounds
    these values one way or the other (ffmpeg's scaler gives floor or ceiling),
    so a value within 2 of the image's grey decodes within 2 whichever way.
    """
    width, height = size
    planes = np.frombuffer(frame, dtype=np.uint8)
    luma = planes[: width * height].reshape(height, width)
    step = 1 if layout == "444" else 2
    chroma = planes[width * height :].reshape(2, height // step, width // step)
    y = (luma[ys, xs].astype(np.float64) - 16) / 219
    cb = (chroma[0][ys // step, xs // step].astype(np.float64) - 128) / 224
    cr = (chroma[1][ys // step, xs // step].astype(np.float64) - 128) / 224
    red = y + 2 * (1 - KR) * cr
    blue = y + 2 * (1 - KB) * cb
    green = (y - KR * red - KB * blue) / (1 - KR - KB)
    return np.stack([red, green, blue], axis=-1) * 255
