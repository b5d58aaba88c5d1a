"""Editors' and archivists' files (ProRes, DNxHR, FFV1): every distinct image coded once.

These codecs code each frame alone (intra only), so a still image coded once
is a frame that stands for every frame showing it. Each distinct image is
coded by one short ffmpeg run, in parallel; one more ffmpeg process then
muxes the timeline's frames, the same few coded frames over and over, into
the .mov or .mkv without decoding (see :mod:`afterimage_video.output.container.ebml`).
The cost follows the distinct images, and the writing follows the disk.

Profiles:

- ``prores`` (.mov, the default there): ProRes 422 HQ, 10-bit 4:2:2, fourcc
  apch, vendor apl0.
- ``prores-4444`` (.mov): ProRes 4444, 10-bit 4:4:4 (no alpha), fourcc ap4h.
- ``dnxhr`` (.mov): DNxHR HQX, 10-bit 4:2:2. The encoder reads whole 16 x 16
  macroblocks from the picture it is given, past its right and bottom edges
  (and the bundled ffmpeg crashes where nothing is there): it is given a
  picture padded to whole macroblocks with its edge pixels, cropped back to the
  size in the filter graph, so that what it reads is there and is the edge.
- ``archive`` (.mkv): FFV1 version 3, RGB (planar GBR, no matrix), every frame
  a keyframe, slice CRCs: decoded pixels equal the stills. The picture is cut
  into 2 x 2 slices, or as many more as its size needs (:func:`ffv1_slices`).

The RGB -> Y'CbCr conversion is :func:`afterimage_video.output.codec.colour.ycbcr_planes`
(BT.709, limited range). The .mkv is tagged BT.709 primaries with the sRGB
transfer (Matroska takes H.273's codes); a .mov says BT.709 for the transfer
too, in its nclc atom and in each ProRes frame header, since neither defines
an sRGB code (see :data:`afterimage_video.output.codec.colour.MOV_TRANSFER`). A .mov
holds only the atoms QuickTime defines: the ProRes track description that
ffmpeg's Matroska encoder gives (its fourcc as private data) is dropped, which
ffmpeg's .mov muxer would otherwise keep as an FFmpeg-private ``glbl`` atom,
and the fourcc is named to the muxer instead. A .mov has no edit list and
starts with a keyframe, so players loop it seamlessly, and can carry a start
timecode.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError, InternalError
from afterimage_video.output.codec.colour import (
    MOV_TRANSFER,
    TAGS,
    gbr_planes,
    setparams_filter,
    ycbcr_planes,
)
from afterimage_video.output.container import ebml
from afterimage_video.output.container.mux import Muxing, copy_arguments, frame_tick
from afterimage_video.output.container.quicktime import set_vendor
from afterimage_video.output.export.formats import size_problem
from afterimage_video.output.ffmpeg.encoders import quiet_ffmpeg, raw_frames, require_encoder
from afterimage_video.output.ffmpeg.piping import run_fed, run_ffmpeg
from afterimage_video.output.timing.timeline import Timeline

TICK_NS = 1000  # the pipe's time base, 1 us: fine enough that every rescale is exact


@dataclass(frozen=True)
class IntraProfile:
    name: str
    container: str  # "mov" or "mkv"
    encoder: str
    pix_fmt: str
    layout: str | None  # chroma layout of the Y'CbCr we compute; None: RGB
    codec_options: tuple[str, ...]
    fourcc: bytes | None = None  # the sample description's codec, where a vendor is set
    vendor: bytes | None = None
    sliced: bool = False  # FFV1: the slice count, chosen from the size, is added
    padded_to: int = 1  # the picture handed over padded to a multiple of this, then cropped

    def describe(self) -> str:
        return f"the {self.name} profile"

    def options(self, width: int, height: int) -> tuple[str, ...]:
        """The encoder's options for a picture of `width` x `height`."""
        if not self.sliced:
            return self.codec_options
        return (*self.codec_options, "-slices", str(ffv1_slices(width, height)))

    @property
    def transfer(self) -> str:
        return MOV_TRANSFER if self.container == "mov" else TAGS["color_trc"]


PROFILES = {
    "prores": IntraProfile(
        "prores",
        "mov",
        "prores_ks",
        "yuv422p10le",
        "422",
        ("-profile:v", "hq", "-vendor", "apl0"),
        b"apch",
        b"apl0",
    ),
    "prores-4444": IntraProfile(
        "prores-4444",
        "mov",
        "prores_ks",
        "yuv444p10le",
        "444",
        ("-profile:v", "4444", "-vendor", "apl0", "-alpha_bits", "0"),
        b"ap4h",
        b"apl0",
    ),
    "dnxhr": IntraProfile(
        "dnxhr",
        "mov",
        "dnxhd",
        "yuv422p10le",
        "422",
        # Its rate control keeps (qmax + 1) x 8 bytes a macroblock, in one allocation that
        # ffmpeg caps below 2 GiB: at 8192 x 8192 the default qmax 1024 is just over it.
        # No picture of ours comes near a quantiser of 1022 (the files are the same).
        ("-profile:v", "dnxhr_hqx", "-qmax", "1022"),
        padded_to=16,
    ),
    "archive": IntraProfile(
        "archive",
        "mkv",
        "ffv1",
        "gbrp",
        None,
        ("-level", "3", "-g", "1", "-slicecrc", "1", "-context", "1"),
        sliced=True,
    ),
}
# ffmpeg's FFV1 encoder (libavcodec/ffv1enc.c) takes a slice count only where it can lay
# that many slices out as a grid of h across by v down, v <= h < 2 v (<= 2 v in newer
# versions), no slice over this limit of its samples times (bits + 1) times the planes.
FFV1_SLICE_LIMIT = 8 << 24
FFV1_BITS, FFV1_PLANES = 8, 3  # gbrp: 8-bit G, B and R planes


def ffv1_slices(width: int, height: int) -> int:
    """The slices of an FFV1 picture: a square grid, 2 x 2 where the slices are small enough
    (decoders share them out among 4 threads), else the next that makes them so; 4096 x 4096
    takes 2 x 2, 8192 x 8192 4 x 4. A square grid is one the encoder lays out as asked."""
    per_sample = (FFV1_BITS + 1) * FFV1_PLANES
    for across in range(2, min(width, height) + 1):
        if math.ceil(width / across) * math.ceil(height / across) * per_sample <= FFV1_SLICE_LIMIT:
            return across * across
    message = f"{width}x{height} px is too large for FFV1's slices"
    raise ValueError(message)  # beyond the sizes the tool takes (limits.MAX_SIDE)


DEFAULT_PROFILE = {"mov": "prores", "mkv": "archive"}


def check_profile(profile: IntraProfile, width: int, height: int) -> None:
    """Refuse a size the profile's codec cannot take (formats.size_problem), or a profile
    whose encoder this ffmpeg lacks."""
    problem = size_problem(profile.container, profile.name, width, height)
    if problem is not None:
        raise InputError(problem)
    require_encoder(profile.encoder, profile.describe())


def raw_frame(image: RGB, profile: IntraProfile) -> bytes:
    if profile.layout is None:
        return gbr_planes(image)
    return ycbcr_planes(image, 10, profile.layout)


def padded(image: RGB, multiple: int) -> RGB:
    """The image grown right and down to a multiple of `multiple` px, its edge pixels repeated."""
    height, width = image.shape[:2]
    grow = ((0, -height % multiple), (0, -width % multiple), (0, 0))
    return image if grow == ((0, 0), (0, 0), (0, 0)) else np.pad(image, grow, mode="edge")


def encode_still(image: RGB, profile: IntraProfile, fps: Fraction) -> ebml.CodedStill:
    """One image as one coded frame, with the track description the encoder gave it."""
    height, width = image.shape[:2]
    given = padded(image, profile.padded_to)
    filters = setparams_filter(rgb=profile.layout is None, transfer=profile.transfer)
    if given is not image:  # the encoder gets the size asked for, over the padded picture
        filters = f"crop={width}:{height}:0:0,{filters}"
    given_height, given_width = given.shape[:2]
    command = [*quiet_ffmpeg(), *raw_frames(profile.pix_fmt, given_width, given_height, fps)]
    command += ["-i", "pipe:0", "-vf", filters, "-c:v", profile.encoder]
    command += ["-pix_fmt", profile.pix_fmt, *profile.options(width, height)]
    command += ["-threads", "1", "-frames:v", "1", "-fflags", "+bitexact", "-f", "matroska"]
    command.append("pipe:1")
    still = ebml.coded_still(run_ffmpeg(command, raw_frame(given, profile), "coding an image"))
    if profile.fourcc is not None:  # the fourcc goes to the muxer by name (see mux_command)
        still = ebml.without_codec_private(still)
    return still


@dataclass(frozen=True)
class IntraVideo:
    """A sequence coded, ready to be muxed: each image's frame, the timeline, the profile."""

    stills: Mapping[str, ebml.CodedStill]
    timeline: Timeline
    profile: IntraProfile
    timecode: str | None = None


def encode_video(
    images: Mapping[str, RGB], timeline: Timeline, profile: IntraProfile, timecode: str | None
) -> IntraVideo:
    """Code every image the timeline shows, once each, side by side."""
    names = list(timeline.images)
    first = images[names[0]]
    check_profile(profile, first.shape[1], first.shape[0])
    workers = max(1, min(len(names), os.cpu_count() or 1))
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(encode_still, images[name], profile, timeline.fps) for name in names]
        try:
            coded = [future.result() for future in futures]
        except BaseException:
            for future in futures:
                future.cancel()
            raise
    if len({still.track_entry for still in coded}) != 1:
        message = "the encoder described the images' tracks differently; cannot join them"
        raise InternalError(message)
    return IntraVideo(dict(zip(names, coded, strict=True)), timeline, profile, timecode)


def mux_command(path: Path, video: IntraVideo) -> list[str]:
    """The Matroska pipe from stdin into the .mov or .mkv, timed by container.mux's rule (the
    pipe's own timestamps are replaced)."""
    profile = video.profile
    container = "mov" if profile.container == "mov" else "matroska"
    fourcc = None if profile.fourcc is None else profile.fourcc.decode("ascii")
    muxing = Muxing(container, video.timecode if container == "mov" else None, fourcc)
    command = [*quiet_ffmpeg(), "-y", "-f", "matroska", "-i", "pipe:0"]
    return [*command, *copy_arguments(video.timeline.fps, muxing), str(path)]


def pipe_pieces(video: IntraVideo) -> Iterator[bytes]:
    """The Matroska stream of the timeline: the header, then every frame, the same few coded
    frames over and over, at its tick by the rule (frame N at N / fps)."""
    first = next(iter(video.stills.values()))
    yield ebml.stream_header(first.track_entry, TICK_NS)
    ticks_per_second = 10**9 // TICK_NS
    frame = 0
    for segment in video.timeline.segments:
        coded = video.stills[segment.image].frame
        for _ in range(segment.frame_count):
            yield from ebml.cluster(
                frame_tick(frame, video.timeline.fps, ticks_per_second), [coded]
            )
            frame += 1


def mux(path: Path, video: IntraVideo) -> None:
    """Write a coded sequence to `path` (a temporary name: see atomic.write_all)."""
    pieces = pipe_pieces(video)
    run_fed(mux_command(path, video), lambda stdin: stdin.writelines(pieces), path)
    profile = video.profile
    if profile.vendor is not None and profile.fourcc is not None:
        set_vendor(path, {profile.fourcc}, profile.vendor)


def intra_writer(video: IntraVideo) -> Callable[[Path], None]:
    """A writer for :func:`afterimage_video.output.export.atomic.write_all`; the coding is done."""

    def write(path: Path) -> None:
        mux(path, video)

    return write
