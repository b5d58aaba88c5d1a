"""HEVC (H.265) MP4 for 4K exhibition players, tagged hvc1; each distinct image coded once.

As for H.264 (see :mod:`afterimage_video.output.codec.h264`), x265 codes an image as
an IDR picture and a P picture whose source is the decoded IDR picture, so
that it codes no residual and every block is a skip. Every later frame of the
image is that P picture again with only ``slice_pic_order_cnt_lsb`` changed,
the one field that orders HEVC pictures; it has a fixed width and sits in the
slice header before the byte-aligned slice data, so rewriting it leaves the
rest bit for bit. Temporal motion vector prediction is off (a skip's merge
candidates then come from its own picture only, the same for every copy), and
so is SAO (its offsets would be added again on every copy). The copies are
decoded and compared before muxing, as for H.264.

As the browser profile does, each image's decoded IDR picture is read at the cell
centres (the probes): where one strays more than MAX_GREY_ERROR from its grey (small
squares next to sharp blur bands cost bits), the image is coded again at a lower crf, down
to LOWEST_BROWSER_CRF, and a note says so; the decode is made anyway (it is the P
picture's source), so the check costs next to nothing when the first crf passes.

Each image's run of frames starts with an IDR picture at least every 2 s, so
GOPs are closed and players can seek; there are no B-frames. The MP4 is tagged
``hvc1`` (QuickTime and Apple players need it), with the parameter sets only
in the sample description; x265 picks the lowest level that fits the size and
rate, and the BT.709 tags travel in the stream's VUI.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path

import numpy as np

from afterimage_video.arrays import RGB, Mask
from afterimage_video.errors import InputError, InternalError, OutputError
from afterimage_video.output.codec.colour import ycbcr_planes
from afterimage_video.output.codec.hevc import HevcStill, still_from_stream, with_conformance_window
from afterimage_video.output.codec.still import (
    FRAMECRC_OUTPUT,
    check_decoded_copies,
    check_stream,
    keyframe_interval,
    stream_pieces,
)
from afterimage_video.output.container.mux import Muxing, copy_arguments
from afterimage_video.output.export.formats import size_problem
from afterimage_video.output.export.mp4_options import LOWEST_BROWSER_CRF
from afterimage_video.output.export.mp4_probes import (
    allowed_error,
    crf_steps,
    lowered_crf_note,
    probe_error,
)
from afterimage_video.output.ffmpeg.encoders import quiet_ffmpeg, raw_frames, require_encoder
from afterimage_video.output.ffmpeg.piping import run_fed, run_ffmpeg
from afterimage_video.output.timing.framerate import fps_text
from afterimage_video.output.timing.timeline import Timeline

KEYFRAME_SECONDS = Fraction(2)
MIN_CODING_BLOCK = 8  # x265's smallest coding block (min-cu-size): pictures are whole ones
X265_PARAMS = ":".join(
    (
        "bframes=0",
        "open-gop=0",
        "scenecut=0",
        "sao=0",
        "temporal-mvp=0",
        "repeat-headers=1",
        "aud=1",
        "info=0",
        "frame-threads=1",
        "pools=1",
        "aq-mode=0",
        "cutree=0",
        "rc-lookahead=0",
        "colorprim=bt709",
        "transfer=iec61966-2-1",
        "colormatrix=bt709",
        "range=limited",
        "log-level=error",
    )
)


def _encode(frames: bytes, size: tuple[int, int], count: int, fps: Fraction, crf: float) -> bytes:
    width, height = size
    command = [*quiet_ffmpeg(), *raw_frames("yuv420p", width, height, fps)]
    command += ["-i", "pipe:0", "-c:v", "libx265", "-crf", f"{crf:g}", "-preset", "medium"]
    command += ["-x265-params", X265_PARAMS, "-frames:v", str(count), "-f", "hevc", "pipe:1"]
    return run_ffmpeg(command, frames, "coding an image with x265")


def coded_size(width: int, height: int) -> tuple[int, int]:
    """The picture x265 is given: each side a whole number of its smallest coding blocks."""

    def whole(side: int) -> int:
        return -(-side // MIN_CODING_BLOCK) * MIN_CODING_BLOCK

    return whole(width), whole(height)


@dataclass(frozen=True)
class CodedStill:
    """One image's pictures, the crf they were coded at and how far its probes decode."""

    still: HevcStill
    crf: float
    error: float  # the largest decoded deviation at the probes, in 1/255
    allowed: float  # the most it may be (a grey's or a colour's, see mp4_probes)


def encode_still(image: RGB, fps: Fraction, crf: float, probes: Mask | None = None) -> CodedStill:
    """The IDR picture, then a P picture whose source is that IDR decoded: all skips; at the
    first crf from `crf` down whose IDR keeps the probes' greys.

    x265 codes whole 8 x 8 blocks; given another size it pads the picture itself
    and crops it in the SPS, and its P picture then sees a source whose padding
    (the decoded picture's edge repeated) differs from the IDR's decoded
    padding: at low rates (1 or 2 fps, where its rate control spends more) it
    codes that difference, and the "copy" changes the picture's last rows. So
    the padding is done here, by repeating the edge, the P picture's source is
    the whole decoded picture, padding included, and the crop is written into
    the SPS afterwards (:func:`with_conformance_window`).
    """
    height, width = image.shape[:2]
    size = coded_size(width, height)
    padded = np.pad(image, ((0, size[1] - height), (0, size[0] - width), (0, 0)), mode="edge")
    source = ycbcr_planes(padded, 8, "420")
    ys, xs = np.nonzero(probes) if probes is not None else (np.zeros(0, int), np.zeros(0, int))
    allowed = allowed_error(image, ys, xs) if len(ys) else 0.0
    decode = [*quiet_ffmpeg(), "-f", "hevc", "-i", "pipe:0"]
    decode += ["-f", "rawvideo", "-pix_fmt", "yuv420p", "pipe:1"]
    for attempt in crf_steps(crf, LOWEST_BROWSER_CRF):
        keyframe = _encode(source, size, 1, fps, attempt)
        reference = run_ffmpeg(decode, keyframe, "decoding the keyframe")
        error = probe_error(reference, size, image, ys, xs, "420")
        if error <= allowed:
            break
    still = still_from_stream(_encode(source + reference, size, 2, fps, attempt))
    if size != (width, height):
        vps, sps, pps = still.parameter_sets
        cropped = with_conformance_window(sps, size[0] - width, size[1] - height)
        still = replace(still, parameter_sets=(vps, cropped, pps))
    return CodedStill(still, attempt, error, allowed)


def check_repeats(stills: Sequence[HevcStill]) -> None:
    """Decode each image's check frames (its IDR, its P picture and two rewritten copies)
    and check that they are one picture each."""
    command = [*quiet_ffmpeg(), "-f", "hevc", "-i", "pipe:0", *FRAMECRC_OUTPUT, "pipe:1"]
    framecrc = run_ffmpeg(command, check_stream(stills), "checking the repeated frames")
    check_decoded_copies(framecrc.decode(), len(stills), command, "x265")


@dataclass(frozen=True)
class HevcVideo:
    """A sequence coded and checked, ready to be muxed: each image's still, the timeline."""

    stills: Mapping[str, HevcStill]
    timeline: Timeline
    timecode: str | None
    crf: float = 0.0  # the crf asked for
    coded: Mapping[str, CodedStill] = field(default_factory=dict)

    @property
    def crfs(self) -> dict[str, float]:
        """The crf each image was coded at."""
        return {name: coded.crf for name, coded in self.coded.items()}

    def notes(self) -> tuple[str, ...]:
        """A line for every image coded at a lower crf than asked, and why."""
        return tuple(
            lowered_crf_note(name, coded.crf, self.crf, coded.allowed)
            for name, coded in self.coded.items()
            if coded.crf != self.crf
        )


def encode_video(
    images: Mapping[str, RGB],
    timeline: Timeline,
    crf: float,
    timecode: str | None,
    probes: Mask | None = None,
) -> HevcVideo:
    names = list(timeline.images)
    first = images[names[0]]
    height, width = first.shape[:2]
    problem = size_problem("mp4", "hevc", width, height)
    if problem is not None:
        raise InputError(problem)
    require_encoder("libx265", "the hevc profile")
    workers = max(1, min(len(names), 2))  # x265 is threaded itself; 2 side by side
    with ThreadPoolExecutor(max_workers=workers) as pool:
        found = pool.map(lambda name: encode_still(images[name], timeline.fps, crf, probes), names)
        coded = dict(zip(names, found, strict=True))
    for name, each in coded.items():
        if each.error > each.allowed:
            message = (
                f"{name}: decoded greys stray {each.error:.1f}/255 from the image even at"
                f" crf {each.crf:g}; use --profile exact"
            )
            raise OutputError(message)
    stills = {name: each.still for name, each in coded.items()}
    if len({still.parameter_sets for still in stills.values()}) != 1:
        message = "x265 gave the images different parameter sets; cannot join them"
        raise InternalError(message)
    check_repeats(list(stills.values()))
    return HevcVideo(stills, timeline, timecode, crf, coded)


def mux_command(path: Path, video: HevcVideo) -> list[str]:
    """Raw HEVC from stdin into an MP4 tagged hvc1, timed by container.mux's rule."""
    fps = video.timeline.fps
    command = [*quiet_ffmpeg(), "-y", "-f", "hevc", "-framerate", fps_text(fps), "-i", "pipe:0"]
    command += copy_arguments(fps, Muxing("mp4", video.timecode, "hvc1", faststart=True))
    return [*command, str(path)]


def hevc_writer(video: HevcVideo) -> Callable[[Path], None]:
    """A writer for :func:`afterimage_video.output.export.atomic.write_all`; coded beforehand."""

    def write(path: Path) -> None:
        longest = keyframe_interval(KEYFRAME_SECONDS, video.timeline.fps)
        pieces = stream_pieces(video.stills, video.timeline, longest)
        run_fed(mux_command(path, video), lambda stdin: stdin.writelines(pieces), path)

    return write
