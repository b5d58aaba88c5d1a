"""Reading QuickTime atoms, and setting the vendor of a ProRes sample description.

Final Cut and other Apple software expect ProRes written by Apple's codec:
vendor 'apl0' in the video sample description. ffmpeg's muxer always writes
its own vendor ('FFMP'), whatever the encoder's -vendor option says (that goes
into the frames only), so the four bytes are set here after muxing; nothing
else in the file moves.
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from afterimage_video.errors import InternalError

CONTAINERS = {b"moov", b"trak", b"mdia", b"minf", b"stbl", b"edts", b"dinf"}
VENDOR_OFFSET = 20  # size, type, 6 reserved, data reference index, version, revision


@dataclass(frozen=True)
class Atom:
    kind: bytes
    start: int  # offset of the atom's header in the file
    header: int  # header length: 8, or 16 with a 64-bit size
    size: int

    @property
    def body(self) -> int:
        return self.start + self.header


def _atoms(stream: BinaryIO, start: int, end: int) -> Iterator[Atom]:
    position = start
    while position + 8 <= end:
        stream.seek(position)
        size, kind = struct.unpack(">I4s", stream.read(8))
        header = 8
        if size == 1:
            (size,) = struct.unpack(">Q", stream.read(8))
            header = 16
        elif size == 0:
            size = end - position
        if size < header or position + size > end:
            message = f"malformed QuickTime atom {kind!r} at byte {position}"
            raise InternalError(message)
        yield Atom(kind, position, header, size)
        position += size


def walk(stream: BinaryIO, start: int, end: int) -> Iterator[tuple[tuple[bytes, ...], Atom]]:
    """Every atom with its path of kinds (moov, trak, ...), descending into containers."""

    def descend(
        path: tuple[bytes, ...], first: int, last: int
    ) -> Iterator[tuple[tuple[bytes, ...], Atom]]:
        for atom in _atoms(stream, first, last):
            yield (*path, atom.kind), atom
            if atom.kind in CONTAINERS:
                yield from descend((*path, atom.kind), atom.body, atom.start + atom.size)

    yield from descend((), start, end)


def atom_paths(path: Path) -> list[tuple[bytes, ...]]:
    """The path of kinds of every atom in a file, for checks (no edit list, a tmcd track)."""
    with path.open("rb") as stream:
        end = stream.seek(0, 2)
        return [kinds for kinds, _ in walk(stream, 0, end)]


def sample_entries(stream: BinaryIO, stsd: Atom) -> Iterator[tuple[bytes, int]]:
    """(fourcc, offset) of every sample description in an stsd atom."""
    first = stsd.body + 8  # version and flags, entry count
    yield from ((atom.kind, atom.start) for atom in _atoms(stream, first, stsd.start + stsd.size))


def set_vendor(path: Path, fourccs: set[bytes], vendor: bytes) -> int:
    """Set the vendor of every sample description whose codec is one of `fourccs`."""
    changed = 0
    with path.open("r+b") as stream:
        end = stream.seek(0, 2)
        stsds = [atom for kinds, atom in walk(stream, 0, end) if kinds[-1] == b"stsd"]
        for stsd in stsds:
            for fourcc, offset in list(sample_entries(stream, stsd)):
                if fourcc in fourccs:
                    stream.seek(offset + VENDOR_OFFSET)
                    stream.write(vendor)
                    changed += 1
    return changed


def vendors(path: Path) -> dict[bytes, bytes]:
    """fourcc -> vendor of every sample description (for tests and checks)."""
    found: dict[bytes, bytes] = {}
    with path.open("rb") as stream:
        end = stream.seek(0, 2)
        stsds = [atom for kinds, atom in walk(stream, 0, end) if kinds[-1] == b"stsd"]
        for stsd in stsds:
            for fourcc, offset in list(sample_entries(stream, stsd)):
                stream.seek(offset + VENDOR_OFFSET)
                found[fourcc] = stream.read(4)
    return found
