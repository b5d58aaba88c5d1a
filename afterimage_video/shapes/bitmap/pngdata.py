"""How many rows of pixels a PNG file really holds.

Pillow decodes a PNG whose compressed pixel data ends early but cleanly (the
zlib stream closed after 100 of 300 rows) without an error, leaving the
missing rows black; a shape drawn from it would silently lose them. So the
data is counted here: the IDAT chunks' zlib stream is inflated piece by piece
(never held whole) and its length compared with what the header's size, bit
depth, colour type and interlacing need.
"""

from __future__ import annotations

import struct
import zlib
from collections.abc import Iterator

SIGNATURE = b"\x89PNG\r\n\x1a\n"
CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}  # by colour type: grey, RGB, palette, grey+alpha, RGBA
# Adam7's seven passes: first column, first row, column step, row step.
ADAM7 = (
    (0, 0, 8, 8),
    (4, 0, 8, 8),
    (0, 4, 4, 8),
    (2, 0, 4, 4),
    (0, 2, 2, 4),
    (1, 0, 2, 2),
    (0, 1, 1, 2),
)
PIECE = 1 << 20


def _chunks(data: bytes) -> Iterator[tuple[bytes, bytes]]:
    position = len(SIGNATURE)
    while position + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[position : position + 8])
        yield kind, data[position + 8 : position + 8 + length]
        position += 12 + length


def _row_bytes(width: int, bits_per_pixel: int) -> int:
    """A row's bytes in the filtered stream: the filter type byte and the packed pixels."""
    return 0 if width == 0 else 1 + (width * bits_per_pixel + 7) // 8


def _stream_bytes(width: int, height: int, bits_per_pixel: int, interlaced: bool) -> int:
    if not interlaced:
        return height * _row_bytes(width, bits_per_pixel)
    total = 0
    for column, row, column_step, row_step in ADAM7:
        columns = max(0, -(-(width - column) // column_step))
        rows = max(0, -(-(height - row) // row_step))
        total += rows * _row_bytes(columns, bits_per_pixel) if columns else 0
    return total


def _inflated_length(compressed: bytes, enough: int) -> int:
    """The length of the inflated stream, counted up to `enough` bytes."""
    inflater = zlib.decompressobj()
    count = 0
    pending = compressed
    while count < enough:
        piece = inflater.decompress(pending, PIECE)
        count += len(piece)
        pending = inflater.unconsumed_tail
        if not piece and not pending:
            break
    return count


def truncation(data: bytes) -> str | None:
    """What a PNG whose pixel data ends early holds ("100 of 300 rows"), else None (a
    complete PNG, or a file that is no PNG or too damaged for this count: Pillow judges it)."""
    if not data.startswith(SIGNATURE):
        return None
    header = b""
    compressed = bytearray()
    for kind, body in _chunks(data):
        if kind == b"IHDR":
            header = body
        elif kind == b"IDAT":
            compressed += body
    if len(header) != 13:
        return None
    width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", header)
    if colour not in CHANNELS:
        return None
    bits_per_pixel = CHANNELS[colour] * depth
    needed = _stream_bytes(width, height, bits_per_pixel, interlace == 1)
    try:
        present = _inflated_length(bytes(compressed), needed)
    except zlib.error:
        return None
    if present >= needed:
        return None
    if interlace == 1:  # its passes each cover the whole image: no row is complete
        return f"{100 * present // needed}% of its interlaced pixel data"
    return f"{present // _row_bytes(width, bits_per_pixel)} of {height} rows"
