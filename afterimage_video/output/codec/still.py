"""A still image coded once and repeated: the interface that H.264 and HEVC both give.

A sequence shows a few images for many frames each. Each image is coded once
as a keyframe (an IDR picture) and a P picture that copies it bit for bit; the
stream is then cut into chunks, each an IDR picture and its copies, at most one
keyframe interval long so that a player can seek. What differs by codec (how a
copy is numbered, what an IDR must change when two follow each other) is the
still's own business; cutting, caching and checking are written once, here.

Whether the copies decode exact is checked by decoding a short stream of each
image's frames (:func:`check_stream`) and comparing the checksums of the
decoded pictures (ffmpeg's ``framecrc``) as one array: every image's frames must
be one picture over and over (:func:`check_decoded_copies`). A copy that is not
exact is a fault of the encoder or of this code, not of the input: an
:class:`~afterimage_video.errors.InternalError` that names the command.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping, Sequence
from fractions import Fraction
from typing import Protocol

import numpy as np

from afterimage_video.errors import InternalError
from afterimage_video.output.timing.timeline import Timeline

# Decoded for each image by the check: its IDR, its P picture, a rewritten copy, and a
# fourth frame (H.264: the IDR numbered 1; HEVC: one more copy). A P picture that leaves
# its reference unchanged leaves it unchanged however often it is repeated, so four
# frames an image settle it.
CHECK_FRAMES = 4
# ffmpeg's output of the check: every decoded frame's checksum, whatever rate the stream's
# timing info implies (at the default output rate a decoder drops or repeats frames of a
# fast stream: 106 fps and up).
FRAMECRC_OUTPUT = ("-fps_mode", "passthrough", "-f", "framecrc")


class RepeatedStill(Protocol):
    """One image coded as an IDR picture and a copy of it, as Annex B bytes."""

    def header(self) -> bytes:
        """The parameter sets that open a stream of this codec's stills."""
        ...

    def chunk(self, frames: int, idrs_before: int) -> bytes:
        """`frames` frames of the image: its IDR picture, then copies; `idrs_before`, the
        IDRs the stream holds before it, tells it apart from the one before."""
        ...

    def check_frames(self) -> bytes:
        """CHECK_FRAMES frames whose decoding shows that the copies are exact."""
        ...


def keyframe_interval(seconds: Fraction, fps: Fraction) -> int:
    """The most frames a chunk holds: a keyframe at least every `seconds`, one at least."""
    return max(1, math.floor(seconds * fps))


def chunk_lengths(frames: int, longest: int) -> tuple[int, ...]:
    """Split a segment into as few chunks of at most `longest` frames as possible, evenly."""
    count = -(-frames // longest)
    base, extra = divmod(frames, count)
    return (base + 1,) * extra + (base,) * (count - extra)


def stream_pieces(
    stills: Mapping[str, RepeatedStill], timeline: Timeline, longest: int
) -> Iterator[bytes]:
    """The whole stream of the timeline, in pieces: the header, then every segment's chunks,
    each made once and reused wherever the same image shows as long again."""
    yield next(iter(stills.values())).header()
    chunks: dict[tuple[str, int, int], bytes] = {}
    idrs = 0
    for segment in timeline.segments:
        for length in chunk_lengths(segment.frame_count, longest):
            # Only the IDRs' parity matters (H.264 numbers them 0, 1, 0, ...).
            key = (segment.image, length, idrs % 2)
            if key not in chunks:
                chunks[key] = stills[segment.image].chunk(length, idrs)
            yield chunks[key]
            idrs += 1


def check_stream(stills: Sequence[RepeatedStill]) -> bytes:
    """Every image's check frames in one stream, for one decoder to check them all."""
    return stills[0].header() + b"".join(still.check_frames() for still in stills)


def framecrc_checksums(framecrc: str) -> np.ndarray[tuple[int], np.dtype[np.uint32]]:
    """The checksum of each decoded frame in ffmpeg's framecrc output, in order.

    Each frame is a line ``stream, dts, pts, duration, size, 0xCHECKSUM``;
    lines starting with ``#`` describe the streams.
    """
    lines = [line for line in framecrc.splitlines() if line.strip() and not line.startswith("#")]
    return np.array([int(line.rsplit(",", 1)[-1], 16) for line in lines], dtype=np.uint32)


def copies_exact(checksums: np.ndarray[tuple[int], np.dtype[np.uint32]], images: int) -> bool:
    """Whether the decoded check stream is, for each of `images` images, CHECK_FRAMES frames
    of one picture."""
    if checksums.size != images * CHECK_FRAMES:
        return False
    frames = checksums.reshape(images, CHECK_FRAMES)
    return bool((frames == frames[:, :1]).all())


def check_decoded_copies(
    framecrc: str, images: int, command: Sequence[str], encoder: str = "the encoder"
) -> None:
    """Refuse a check stream that did not decode, for each image, to one picture repeated:
    a fault of `encoder` or of the copies written here, told with the `command` that
    decoded it."""
    checksums = framecrc_checksums(framecrc)
    if copies_exact(checksums, images):
        return
    shown = ", ".join(f"{value:08x}" for value in checksums)
    message = (
        f"{encoder}'s repeat frame is not an exact copy of its image ({images} images,"
        f" {CHECK_FRAMES} frames each; decoded checksums: {shown or 'none'})"
    )
    raise InternalError(message, command)
