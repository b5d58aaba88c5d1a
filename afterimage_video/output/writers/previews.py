"""The predicted afterimage written out: preview-K.png stills and a video of it fading.

The images come from :mod:`afterimage_video.perception.previews`; this module
reads the timeline for them (which images it shows, for how long) and turns
them into writers for :func:`afterimage_video.output.export.atomic.write_all`, so they
are written with the render's other outputs, all or none.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from fractions import Fraction
from pathlib import Path
from typing import IO

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.output.codec.yuv import to_yuv420p
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.ffmpeg.encoders import quiet_ffmpeg, raw_frames
from afterimage_video.output.ffmpeg.piping import run_fed
from afterimage_video.output.timing.shown import BIAS, TRIGGER, shown_image
from afterimage_video.output.timing.timeline import Segment, Timeline
from afterimage_video.output.writers.mp4 import encoder_arguments
from afterimage_video.output.writers.stills import png_writer
from afterimage_video.perception.previews import OnScreen, Seconds

Writer = Callable[[Path], None]
PREVIEW_OPTIONS = Mp4Options(preset="veryfast")


def preview_name(k: int) -> str:
    return f"preview-{k}.png"


def preview_writers(directory: Path, images: Iterable[RGB]) -> dict[Path, Writer]:
    """preview-K.png for trigger K (from 1), each the percept at the trigger's onset."""
    return {directory / preview_name(k): png_writer(image) for k, image in enumerate(images, 1)}


def timeline_seconds(timeline: Timeline) -> Seconds:
    """The bias's and each trigger's seconds on screen, as the timeline's first play shows
    them (its card and rest, which come before the bias or after the triggers, aside)."""
    bias: int | None = None
    triggers: dict[int, int] = {}
    for segment in timeline.segments:
        shown = shown_image(segment.image)
        if shown.kind == BIAS and bias is None:
            bias = segment.frame_count
        elif shown.kind == TRIGGER:
            triggers.setdefault(shown.trigger, segment.frame_count)
    if bias is None or sorted(triggers) != list(range(1, len(triggers) + 1)):
        message = f"a timeline of {', '.join(timeline.images)} has no bias and triggers 1..K"
        raise ValueError(message)
    return Seconds(
        bias=float(Fraction(bias) / timeline.fps),
        triggers=tuple(float(Fraction(triggers[k]) / timeline.fps) for k in sorted(triggers)),
    )


def first_play(timeline: Timeline, plays: int) -> tuple[Segment, ...]:
    """The segments of one play of a timeline that repeats its play `plays` times."""
    return timeline.segments[: len(timeline.segments) // plays]


def on_screen(segments: Iterable[Segment], images: Mapping[str, RGB]) -> tuple[OnScreen, ...]:
    """The segments as the model takes them: each image as displayed, how many frames."""
    return tuple(
        OnScreen(images[s.image], s.frame_count, shown_image(s.image).adapts) for s in segments
    )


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
    """An H.264 MP4 of the frames, fed one at a time: the browser profile's settings but for
    x264's veryfast preset, since a preview holds a whole play (its 20 s of bias too) frame
    by frame, which the medium preset codes at half the speed for little gain."""

    def write(path: Path) -> None:
        width, height = size
        command = [*quiet_ffmpeg(), "-y", *raw_frames("yuv420p", width, height, fps)]
        command += ["-i", "-", *encoder_arguments(PREVIEW_OPTIONS)]
        command += ["-movflags", "+faststart", "-f", "mp4", str(path)]

        def feed(stdin: IO[bytes]) -> None:
            last: tuple[RGB | None, bytes] = (None, b"")
            for frame in frames():
                # A held image comes as the same array, frame after frame: converted once.
                if frame is not last[0]:
                    last = (frame, to_yuv420p(frame))
                stdin.write(last[1])

        run_fed(command, feed, path, "encoding the preview video")

    return write
