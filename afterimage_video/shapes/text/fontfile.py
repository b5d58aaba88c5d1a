"""Font files as fontTools reads them, with errors a user can act on.

fontTools reads TTF, OTF, WOFF and WOFF2 (with brotli) and collections
(TTC/OTC, one font picked by its number: ``--font FILE.ttc#N``). It reads a
table only when it is first used, so a truncated or damaged file would fail
deep inside the drawing with whatever exception the damaged bytes cause. Here
every table's bytes are read and the tables the layout needs are decompiled
when the font is opened, and the glyph drawing runs under :func:`font_data`,
which turns the exceptions fontTools raises on bad data into one
:class:`FontError` naming the file.
"""

from __future__ import annotations

import contextlib
import io
import logging
import re
import struct
import zlib
from collections.abc import Iterator
from pathlib import Path

from fontTools.ttLib import TTFont, TTLibError

from afterimage_video.errors import FontError

# What fontTools raises on bytes that are not what a table says (checked on truncated and
# byte-flipped fonts): its own error, and the struct, index and value errors of unpacking.
FONT_DATA_ERRORS = (
    TTLibError,
    struct.error,
    IndexError,
    KeyError,
    AssertionError,
    ValueError,
    TypeError,
    EOFError,
    OverflowError,
    zlib.error,
)
# The tables the layout reads: metrics, the character map, and the glyphs' outlines.
NEEDED_TABLES = ("head", "hhea", "maxp", "hmtx", "cmap")
COLLECTION_TAG = b"ttcf"
NUMBERED = re.compile(r"(.+)#(\d{1,6})")


def split_reference(reference: Path) -> tuple[Path, int | None]:
    """`FILE#N` (font N of a collection) to (FILE, N); any other path to (path, None). A file
    whose own name ends in #digits is taken as it is."""
    match = NUMBERED.fullmatch(str(reference))
    if match is None or reference.exists():
        return reference, None
    return Path(match.group(1)), int(match.group(2))


def collection_size(data: bytes) -> int | None:
    """The number of fonts in a TTC/OTC collection's header, None for a single font."""
    if not data.startswith(COLLECTION_TAG) or len(data) < 12:
        return None
    return int.from_bytes(data[8:12], "big")


def _check_number(data: bytes, path: Path, number: int | None) -> int:
    """The font number to read: 0 of a single font, N of a collection (which needs one)."""
    size = collection_size(data)
    if size is None:
        if number not in (None, 0):
            message = f"{path}: a single font, not a collection; give it without #{number}"
            raise FontError(message)
        return 0
    if number is None or number >= size:
        message = (
            f"{path}: a collection of {size} fonts; pick one as {path}#0 to {path}#{size - 1}"
            if number is None
            else f"{path}: a collection of {size} fonts, #0 to #{size - 1}; there is no #{number}"
        )
        raise FontError(message)
    return number


@contextlib.contextmanager
def font_data(path: Path) -> Iterator[None]:
    """Turn fontTools' exceptions on bad font data into a FontError naming the file, and keep
    its warnings about tables it repairs (they name its internals) off the terminal."""
    logger = logging.getLogger("fontTools")
    level = logger.level
    logger.setLevel(logging.ERROR + 1)
    try:
        yield
    except FONT_DATA_ERRORS as error:
        detail = str(error).strip() or type(error).__name__
        message = f"{path}: a damaged font: {detail[:120]}; use an undamaged copy of the font"
        raise FontError(message) from None
    finally:
        logger.setLevel(level)


def parse_font(data: bytes, path: Path, number: int | None) -> TTFont:
    """The font in `data` (font `number` of a collection), its tables read and checked."""
    index = _check_number(data, path, number)
    try:
        with font_data(path):
            font = TTFont(io.BytesIO(data), fontNumber=index if collection_size(data) else -1)
            for tag in sorted(font.reader.keys()):
                font.reader[tag]  # reads the table's bytes: a truncated file fails here
            for tag in NEEDED_TABLES:
                font[tag]
            font.getBestCmap()
            font.getGlyphSet()
    except FontError as error:
        if "a damaged font" in str(error) and not _has_font_signature(data):
            message = f"{path}: not a font file (TTF, OTF, WOFF, WOFF2, TTC)"
            raise FontError(message) from None
        raise
    except ImportError as error:  # a WOFF2 where brotli is missing
        message = f"{path}: cannot read this font: {error}"
        raise FontError(message) from None
    return font


def _has_font_signature(data: bytes) -> bool:
    signatures = (b"\x00\x01\x00\x00", b"OTTO", b"true", b"wOFF", b"wOF2", COLLECTION_TAG)
    return data[:4] in signatures
