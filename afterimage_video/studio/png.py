"""PNGs for the studio's page, made quickly: grey, indexed (a palette of at most 256
colours) or RGB, 8 bits, every row "Up"-filtered, deflated at zlib's fastest level.

An update sends three new images, and the page decodes them before it shows them. A
grey render's images are greys and the green crosshair: a hundred colours or so, one byte
a pixel as an indexed PNG, a third of what RGB's three bytes cost to deflate and to decode.
Pillow's encoder tries five filters on every row and takes two to three times as long as
this one; the "Up" filter (each byte less the byte above it) turns the rows of an image of
cells into runs of zeros, which the fastest deflate packs smaller than Pillow's choice.
The format is PNG's own (ISO/IEC 15948): signature, IHDR, PLTE for a palette, one IDAT,
IEND, each chunk with its CRC-32.
"""

from __future__ import annotations

import struct
import zlib
from typing import Any

import numpy as np

from afterimage_video.arrays import RGB, Grey

SIGNATURE = b"\x89PNG\r\n\x1a\n"
GREY, TRUECOLOUR, INDEXED = 0, 2, 3  # IHDR colour types
UP = 2  # the filter type byte that starts each row
LEVEL = 1  # zlib's fastest
PALETTE_SIZE = 256  # the most entries an 8-bit palette holds
# Past this share of pixels that are not grey, an image is taken to be in colour (RGB).
COLOURED_SHARE = 0.01


def chunk(kind: bytes, data: bytes) -> bytes:
    """A PNG chunk: length, type, data, and the CRC-32 of type and data."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def up_filtered(rows: Grey) -> bytes:
    """The scanlines, each led by its filter byte: the first row as it is (nothing above
    it), every other less the row above, modulo 256."""
    filtered = np.empty((rows.shape[0], rows.shape[1] + 1), dtype=np.uint8)
    filtered[:, 0] = UP
    filtered[0, 1:] = rows[0]
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:])  # uint8 wraps: modulo 256
    return filtered.tobytes()


def indexed(image: RGB, coloured: np.ndarray[Any, Any]) -> tuple[Grey, RGB] | None:
    """The image as palette indices and the palette (256 x 3), or None past 256 colours.

    Grey g is entry g, so that the red channel is the indices as it stands; the few pixels
    that are not grey (`coloured`, flat indices: the crosshair's green) take entries of
    levels that no pixel's red has.
    """
    red = np.ascontiguousarray(image[..., 0])
    colours, which = np.unique(image.reshape(-1, 3)[coloured], axis=0, return_inverse=True)
    unused = np.flatnonzero(np.bincount(red.reshape(-1), minlength=PALETTE_SIZE) == 0)
    if len(colours) > len(unused):
        return None
    palette = np.repeat(np.arange(PALETTE_SIZE, dtype=np.uint8)[:, np.newaxis], 3, axis=1)
    palette[unused[: len(colours)]] = colours
    red.reshape(-1)[coloured] = unused[which.reshape(-1)]
    return red, palette


def _png(rows: Grey, width: int, colour: int, palette: RGB | None = None) -> bytes:
    header = struct.pack(">IIBBBBB", width, rows.shape[0], 8, colour, 0, 0, 0)
    chunks = [chunk(b"IHDR", header)]
    if palette is not None:
        chunks.append(chunk(b"PLTE", palette.tobytes()))
    chunks += [chunk(b"IDAT", zlib.compress(up_filtered(rows), LEVEL)), chunk(b"IEND", b"")]
    return SIGNATURE + b"".join(chunks)


def png_bytes(image: RGB) -> bytes:
    """The image (height x width x 3, 8-bit) as a PNG: grey where every pixel is, indexed
    where a palette holds it, else RGB; the same pixels whichever it is."""
    height, width = image.shape[:2]
    pixels = np.ascontiguousarray(image, dtype=np.uint8)
    red = pixels[..., 0]
    coloured = np.flatnonzero((red != pixels[..., 1]) | (red != pixels[..., 2]))
    if coloured.size == 0:
        return _png(red.copy(), width, GREY)
    if coloured.size <= COLOURED_SHARE * red.size:
        found = indexed(pixels, coloured)
        if found is not None:
            return _png(found[0], width, INDEXED, found[1])
    return _png(pixels.reshape(height, width * 3), width, TRUECOLOUR)
