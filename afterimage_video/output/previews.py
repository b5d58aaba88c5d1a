"""The predicted afterimage written out: preview-K.png stills and a video of it fading.

The images come from :mod:`afterimage_video.perception.previews`; this module
only turns them into writers for :func:`afterimage_video.output.atomic.write_all`,
so they are written with the render's other outputs, all or none.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from fractions import Fraction
from pathlib import Path
from typing import IO

from afterimage_video.errors import InputError
from afterimage_video.output.encoders import quiet_ffmpeg, raw_frames
from afterimage_video.output.mp4 import encoder_arguments
from afterimage_video.output.mp4_options import Mp4Options
from afterimage_video.output.piping import run_fed
from afterimage_video.output.stills import RGB, png_writer
from afterimage_video.output.timeline import Timeline
from afterimage_video.output.yuv import to_yuv420p
from afterimage_video.perception.previews import Seconds

Writer = Callable[[Path], None]


def preview_name(k: int) -> str:
    return f"preview-{k}.png"


def preview_writers(directory: Path, images: Iterable[RGB]) -> dict[Path, Writer]:
    """preview-K.png for trigger K (from 1), each the percept at the trigger's onset."""
    return {directory / preview_name(k): png_writer(image) for k, image in enumerate(images, 1)}


def timeline_seconds(timeline: Timeline) -> Seconds:
    """The bias's and each trigger's seconds on screen, as the timeline shows them."""
    frames = {segment.image: segment.frame_count for segment in timeline.segments}
    triggers = sorted((name for name in frames if name != "bias"), key=lambda n: int(n[8:]))
    return Seconds(
        bias=float(Fraction(frames["bias"]) / timeline.fps),
        triggers=tuple(float(Fraction(frames[name]) / timeline.fps) for name in triggers),
    )


def trigger_frame_counts(timeline: Timeline) -> tuple[int, ...]:
    frames = {segment.image: segment.frame_count for segment in timeline.segments}
    return tuple(frames[f"trigger-{k}"] for k in range(1, len(frames)))


def check_preview_video(path: Path, size: tuple[int, int]) -> None:
    if path.suffix.lower() != ".mp4":
        message = f"--preview-video {path}: the preview video is written as .mp4"
        raise InputError(message)
    width, height = size
    if width % 2 or height % 2:
        message = (
            f"--preview-video {path}: size {width}x{height}; the MP4's half-resolution chroma"
            " needs an even width and height"
        )
        raise InputError(message)


def preview_video_writer(
    frames: Callable[[], Iterable[RGB]], size: tuple[int, int], fps: Fraction
) -> Writer:
    """An H.264 MP4 (the browser profile's settings) of the frames, fed one at a time."""

    def write(path: Path) -> None:
        width, height = size
        command = [*quiet_ffmpeg(), "-y", *raw_frames("yuv420p", width, height, fps)]
        command += ["-i", "-", *encoder_arguments(Mp4Options())]
        command += ["-movflags", "+faststart", "-f", "mp4", str(path)]

        def feed(stdin: IO[bytes]) -> None:
            for frame in frames():
                stdin.write(to_yuv420p(frame))

        run_fed(command, feed, path, "encoding the preview video")

    return write
