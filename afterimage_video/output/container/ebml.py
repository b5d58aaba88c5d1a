"""Just enough Matroska (EBML) to carry coded frames from Python to ffmpeg's muxers.

The intra-only codecs (ProRes, DNxHR, FFV1) code every frame alone, so a
still image coded once is a packet that can stand for every frame that shows
it. ffmpeg has no raw demuxer for most of them; a Matroska stream on a pipe
carries such packets with their track description (codec, private data,
colour tags) as ffmpeg's encoder wrote them, and ffmpeg muxes it into the
output without decoding. Reading finds the track and the one frame of a
file that ffmpeg wrote for one image; writing repeats frames in clusters.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from afterimage_video.errors import InternalError

EBML = 0x1A45DFA3
SEGMENT = 0x18538067
INFO = 0x1549A966
TIMESTAMP_SCALE = 0x2AD7B1
TRACKS = 0x1654AE6B
TRACK_ENTRY = 0xAE
CLUSTER = 0x1F43B675
TIMESTAMP = 0xE7
SIMPLE_BLOCK = 0xA3
BLOCK_GROUP = 0xA0
BLOCK = 0xA1
CODEC_ID = 0x86
CODEC_PRIVATE = 0x63A2

UNKNOWN_SIZE = b"\x01\xff\xff\xff\xff\xff\xff\xff"  # a live stream's segment: read to its end
MASTERS = {SEGMENT, TRACKS, TRACK_ENTRY, CLUSTER, BLOCK_GROUP}  # what read descends into
# The relative timestamp of a block is a signed 16-bit number of ticks after its cluster's.
FRAMES_PER_CLUSTER = 2**15 - 1


@dataclass(frozen=True)
class Element:
    ident: int
    payload: bytes


def _vint(data: bytes, position: int, keep_marker: bool) -> tuple[int, int]:
    """An EBML variable-length number at `position`: (value, position after it)."""
    if position >= len(data):
        raise InternalError("Matroska data ends early")
    first = data[position]
    length = 1
    while length <= 8 and not first & (0x80 >> (length - 1)):
        length += 1
    if length > 8 or position + length > len(data):
        raise InternalError("Matroska data holds a malformed number")
    value = first if keep_marker else first & (0xFF >> length)
    for byte in data[position + 1 : position + length]:
        value = (value << 8) | byte
    return value, position + length


def elements(data: bytes) -> Iterator[Element]:
    """The elements of one level, in order; a master of unknown size holds the rest."""
    position = 0
    while position < len(data):
        ident, position = _vint(data, position, keep_marker=True)
        size_start = position
        size, position = _vint(data, position, keep_marker=False)
        length = position - size_start
        if size == (1 << (7 * length)) - 1:  # all ones: unknown size
            size = len(data) - position
        yield Element(ident, data[position : position + size])
        position += size


def walk(data: bytes) -> Iterator[Element]:
    """Every element, descending into segments, tracks, clusters and block groups."""
    for element in elements(data):
        yield element
        if element.ident in MASTERS:
            yield from walk(element.payload)


@dataclass(frozen=True)
class CodedStill:
    """One image coded as one frame: the track that describes it, and the frame's bytes."""

    track_entry: bytes  # the whole TrackEntry element, as ffmpeg wrote it
    codec_id: str
    codec_private: bytes
    frame: bytes


def _track_number_length(block: bytes) -> int:
    _, after = _vint(block, 0, keep_marker=False)
    return after


def coded_still(data: bytes) -> CodedStill:
    """The track and the single frame of a Matroska file that ffmpeg wrote for one image."""
    entries = [e for e in walk(data) if e.ident == TRACK_ENTRY]
    blocks = [e.payload for e in walk(data) if e.ident in (SIMPLE_BLOCK, BLOCK)]
    if len(entries) != 1 or len(blocks) != 1:
        message = f"the encoder gave {len(entries)} tracks, {len(blocks)} frames for a still"
        raise InternalError(message)
    fields = {e.ident: e.payload for e in elements(entries[0].payload)}
    header = _track_number_length(blocks[0]) + 3  # track, 16-bit timestamp, flags
    return CodedStill(
        element(TRACK_ENTRY, entries[0].payload),
        fields.get(CODEC_ID, b"").decode("ascii", errors="replace"),
        fields.get(CODEC_PRIVATE, b""),
        blocks[0][header:],
    )


def without_codec_private(still: CodedStill) -> CodedStill:
    """The still with its track's CodecPrivate element left out."""
    entry = next(elements(still.track_entry))
    kept = b"".join(
        element(field.ident, field.payload)
        for field in elements(entry.payload)
        if field.ident != CODEC_PRIVATE
    )
    return CodedStill(element(TRACK_ENTRY, kept), still.codec_id, b"", still.frame)


def size_vint(size: int) -> bytes:
    """A size as the shortest EBML number (all ones is kept for 'unknown')."""
    length = 1
    while size >= (1 << (7 * length)) - 1:
        length += 1
    return ((1 << (7 * length)) | size).to_bytes(length, "big")


def element(ident: int, payload: bytes) -> bytes:
    return ident.to_bytes((ident.bit_length() + 7) // 8, "big") + size_vint(len(payload)) + payload


def unsigned(ident: int, value: int) -> bytes:
    return element(ident, value.to_bytes(max(1, (value.bit_length() + 7) // 8), "big"))


def stream_header(track_entry: bytes, tick_ns: int) -> bytes:
    """The start of a live Matroska stream of one track, timestamps in ticks of `tick_ns`."""
    header = b"".join(
        (
            unsigned(0x4286, 1),  # EBMLVersion
            unsigned(0x42F7, 1),  # EBMLReadVersion
            unsigned(0x42F2, 4),  # EBMLMaxIDLength
            unsigned(0x42F3, 8),  # EBMLMaxSizeLength
            element(0x4282, b"matroska"),  # DocType
            unsigned(0x4287, 4),  # DocTypeVersion
            unsigned(0x4285, 2),  # DocTypeReadVersion
        )
    )
    info = element(INFO, unsigned(TIMESTAMP_SCALE, tick_ns))
    tracks = element(TRACKS, track_entry)
    return element(EBML, header) + SEGMENT.to_bytes(4, "big") + UNKNOWN_SIZE + info + tracks


def cluster(first_tick: int, frames: Sequence[bytes]) -> Iterator[bytes]:
    """Frames one tick apart from `first_tick`, each a keyframe of track 1, in pieces.

    The frames are yielded as they are, not joined, so that a cluster of large
    frames (the same few images many times over) costs no memory of its own.
    """
    if len(frames) > FRAMES_PER_CLUSTER:
        message = f"{len(frames)} frames in one cluster; at most {FRAMES_PER_CLUSTER}"
        raise InternalError(message)
    heads = [
        SIMPLE_BLOCK.to_bytes(1, "big")
        + size_vint(len(frame) + 4)
        + b"\x81"  # track 1
        + offset.to_bytes(2, "big", signed=True)
        + b"\x80"  # keyframe
        for offset, frame in enumerate(frames)
    ]
    timestamp = unsigned(TIMESTAMP, first_tick)
    size = len(timestamp) + sum(len(h) + len(f) for h, f in zip(heads, frames, strict=True))
    yield CLUSTER.to_bytes(4, "big") + size_vint(size) + timestamp
    for head, frame in zip(heads, frames, strict=True):
        yield head
        yield frame
