"""Coded frames into MP4, MOV and MKV by ffmpeg's muxers, copied, and timed by one rule.

Every writer hands ffmpeg a stream of frames it has coded already: Annex B
H.264 or HEVC on a pipe (which carry no timestamps), or the Matroska pipe of the
intra-only codecs (:mod:`afterimage_video.output.container.ebml`). ffmpeg copies
them into the container without decoding, and every writer times them by the
same rule, :func:`frame_timestamps`:

    frame N starts at N / fps seconds and lasts 1 / fps, each rounded to the
    nearest tick of the output's time base, halves up.

A .mov or .mp4 track's time scale gives every frame the same whole number of
ticks (:func:`~afterimage_video.output.timing.framerate.frame_duration_ticks`),
so that there the rounding is exact and a player reads the rate back as it
is (24000/1001, 61) and shows every frame. Such a file has no edit list, so a
player looping it starts again on frame 0, seamlessly, and may carry a start
timecode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from afterimage_video.output.timing.framerate import fps_text, frame_duration_ticks

QUICKTIME = ("mp4", "mov")  # the containers whose track time scale is ours to set


def frame_tick(frame: int, fps: Fraction, ticks_per_second: int) -> int:
    """The tick on which `frame` starts, in a time base of `ticks_per_second`: the rule of
    :func:`frame_timestamps`, worked out here (for the Matroska pipe's blocks)."""
    return math.floor(Fraction(frame * ticks_per_second) / fps + Fraction(1, 2))


def frame_timestamps(fps: Fraction) -> str:
    """ffmpeg's ``setts`` bitstream filter that times every packet by the rule: frame N
    (the filter's N) at N / fps, lasting 1 / fps, in the output's time base TB; ffmpeg's
    round() takes halves away from zero, which for these positive numbers is up."""
    rate = fps_text(fps)
    return f"setts=ts=round(N/(({rate})*TB)):duration=round(1/(({rate})*TB))"


@dataclass(frozen=True)
class Muxing:
    """Where the copied frames go: the container ffmpeg writes, and what it is told besides."""

    container: str  # ffmpeg's muxer: "mp4", "mov" or "matroska"
    timecode: str | None = None  # a start timecode (MOV and MP4)
    tag: str | None = None  # the sample description's fourcc: hvc1, apch
    faststart: bool = False  # the index before the frames, for playing while downloading


def copy_arguments(fps: Fraction, muxing: Muxing) -> list[str]:
    """ffmpeg's options for the first input's video, copied into `muxing`'s container and
    timed by the rule; the output's name follows."""
    arguments = ["-map", "0:v", "-c:v", "copy"]
    arguments += [] if muxing.tag is None else ["-tag:v", muxing.tag]
    arguments += ["-bsf:v", frame_timestamps(fps), "-fflags", "+bitexact"]
    if muxing.container in QUICKTIME:
        timescale, _ = frame_duration_ticks(fps)
        arguments += ["-video_track_timescale", str(timescale), "-use_editlist", "0"]
        arguments += [] if muxing.timecode is None else ["-timecode", muxing.timecode]
    arguments += ["-movflags", "+faststart"] if muxing.faststart else []
    return [*arguments, "-f", muxing.container]
