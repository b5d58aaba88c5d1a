"""The film and exhibition formats: .mov and .mkv (intra-only codecs), HEVC MP4, PNG sequences.

Each takes the images a timeline names and returns what :mod:`export` needs:
a writer for :func:`afterimage_video.output.export.atomic.write_all` (or a sequence
already staged beside its folder), notes, and the keys it adds to the manifest.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError, InternalError, OutputError, reworded
from afterimage_video.output.export.atomic import Writer
from afterimage_video.output.export.formats import PNG_SEQUENCE, default_profile, size_problem
from afterimage_video.output.export.request import VideoRequest
from afterimage_video.output.timing.timecode import checked_timecode
from afterimage_video.output.timing.timeline import Timeline
from afterimage_video.output.writers import intra, pngseq

DELIVERY_FORMATS = ("mov", "mkv", PNG_SEQUENCE)  # and .mp4's hevc profile


def preflight(fmt: str, profile: str | None, width: int, height: int) -> None:
    """Refuse, before any rendering, a size the format's profile cannot code
    (formats.size_problem) or an encoder that this ffmpeg lacks (the writers check again,
    for callers that skip this)."""
    problem = size_problem(fmt, profile, width, height)
    if problem is not None:
        raise InputError(problem)
    chosen = profile or default_profile(fmt)
    if chosen in intra.PROFILES:
        intra.check_profile(intra.PROFILES[chosen], width, height)
    elif chosen == "hevc":
        from afterimage_video.output.ffmpeg.encoders import require_encoder

        require_encoder("libx265", "the hevc profile")


@dataclass(frozen=True)
class Delivered:
    writer: Writer | None
    notes: tuple[str, ...] = ()
    manifest: dict[str, Any] = field(default_factory=dict)
    staged: pngseq.Staged | None = None


def delivery_sequence(
    output: Path,
    fmt: str,
    images: Mapping[str, RGB],
    timeline: Timeline,
    request: VideoRequest,
    probes: Any = None,
) -> Delivered:
    """The sequence in one of the delivery formats; an encoder failure names `output`; the
    hevc profile keeps the greys at `probes` (the cell centres) as the browser profile does."""
    if fmt == PNG_SEQUENCE:
        staged = pngseq.stage(output, images, timeline)
        return Delivered(None, staged=staged)
    profile = request.profile or default_profile(fmt) or ""
    timecode = checked_timecode(request.timecode, timeline.fps)
    manifest: dict[str, Any] = {"profile": profile}
    if timecode is not None:
        manifest["timecode"] = timecode
    try:
        if profile == "hevc":
            from afterimage_video.output.writers import hevc

            video = hevc.encode_video(images, timeline, request.mp4.crf, timecode, probes)
            keys = manifest | {"crf": request.mp4.crf, "crf_used": video.crfs}
            return Delivered(hevc.hevc_writer(video), video.notes(), keys)
        coded = intra.encode_video(images, timeline, intra.PROFILES[profile], timecode)
    except (OutputError, InternalError) as error:  # a fault of ffmpeg's names the output too
        raise reworded(error, f"{output}: {error}") from None
    return Delivered(intra.intra_writer(coded), (), manifest)


def any_format_sequence(
    output: Path,
    fmt: str,
    images: Mapping[str, RGB],
    timeline: Timeline,
    request: VideoRequest,
    probes: Any = None,
) -> Delivered:
    """The sequence in any video format but GIF (a playlist's output): MP4 as well."""
    if fmt != "mp4" or request.profile == "hevc":
        return delivery_sequence(output, fmt, images, timeline, request, probes)
    from dataclasses import replace

    from afterimage_video.output.writers.mp4 import encode_video, mp4_writer

    options = replace(request.mp4, timecode=checked_timecode(request.timecode, timeline.fps))
    try:
        video = encode_video(images, timeline, options, probes)
    except (OutputError, InternalError) as error:  # a fault of ffmpeg's names the output too
        raise reworded(error, f"{output}: {error}") from None
    manifest: dict[str, Any] = {"profile": options.profile}
    if options.profile != "exact":
        manifest |= {"crf": options.crf, "crf_used": video.crfs}
    return Delivered(mp4_writer(video), video.notes(), manifest)
