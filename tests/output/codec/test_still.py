"""The repeated still's one check: a decoded check stream, read from ffmpeg's framecrc into an
array, must be every image's frames one picture over and over; anything else is an internal
error naming the command. Both codecs' stills are held to it through the same functions."""

from __future__ import annotations

import subprocess
from fractions import Fraction

import numpy as np
import pytest
from probe import ffmpeg_debian

from afterimage_video.errors import InternalError
from afterimage_video.output.codec.still import (
    CHECK_FRAMES,
    FRAMECRC_OUTPUT,
    check_decoded_copies,
    chunk_lengths,
    copies_exact,
    framecrc_checksums,
    keyframe_interval,
)


def framecrc_of(*greys: int) -> str:
    """Debian's ffmpeg's framecrc of 8 x 8 frames of the given greys, in order."""
    frames = b"".join(bytes([grey]) * 64 for grey in greys)
    command = [ffmpeg_debian(), "-v", "error", "-f", "rawvideo", "-pix_fmt", "gray"]
    command += ["-s", "8x8", "-r", "1", "-i", "pipe:0", *FRAMECRC_OUTPUT, "pipe:1"]
    return subprocess.run(command, input=frames, capture_output=True, check=True).stdout.decode()


def test_the_checksums_are_read_one_a_frame_in_order_past_the_header() -> None:
    text = framecrc_of(10, 10, 200, 10)
    assert text.startswith("#")  # ffmpeg's header lines are skipped
    checksums = framecrc_checksums(text)
    assert checksums.dtype == np.uint32 and checksums.shape == (4,)
    assert checksums[0] == checksums[1] == checksums[3] != checksums[2]
    assert framecrc_checksums("").size == 0


def test_copies_are_exact_only_where_each_image_shows_one_picture_its_frames_long() -> None:
    two_images = framecrc_of(*[10] * CHECK_FRAMES, *[20] * CHECK_FRAMES)
    assert copies_exact(framecrc_checksums(two_images), 2)
    # One image's copy drifts in its last frame; a frame missing; a frame too many.
    drifting = framecrc_checksums(framecrc_of(*[10] * CHECK_FRAMES, *[20] * 3, 21))
    assert not copies_exact(drifting, 2)
    assert not copies_exact(framecrc_checksums(two_images)[:-1], 2)
    assert not copies_exact(framecrc_checksums(two_images), 1)


def test_a_copy_that_is_not_exact_is_an_internal_error_with_the_command() -> None:
    command = ["ffmpeg", "-f", "hevc", "-i", "pipe:0", "-f", "framecrc", "pipe:1"]
    text = framecrc_of(10, 10, 10, 11)
    with pytest.raises(InternalError) as raised:
        check_decoded_copies(text, 1, command, "x265")
    assert str(raised.value).startswith("x265's repeat frame is not an exact copy of its image")
    assert raised.value.command == tuple(command)
    check_decoded_copies(framecrc_of(10, 10, 10, 10), 1, command, "x265")  # one picture: fine


@pytest.mark.parametrize(
    ("frames", "longest", "expected"),
    [(1, 60, (1,)), (60, 60, (60,)), (61, 60, (31, 30)), (125, 60, (42, 42, 41)), (7, 1, (1,) * 7)],
)
def test_a_segment_is_cut_into_as_few_even_chunks_as_the_keyframe_interval_allows(
    frames: int, longest: int, expected: tuple[int, ...]
) -> None:
    assert chunk_lengths(frames, longest) == expected


def test_a_keyframe_comes_at_least_every_interval_and_at_least_every_frame_at_low_rates() -> None:
    assert keyframe_interval(Fraction(2), Fraction(30)) == 60
    assert keyframe_interval(Fraction(2), Fraction(24000, 1001)) == 47  # 47.95 frames: not 48
    assert keyframe_interval(Fraction(1, 4), Fraction(1)) == 1
