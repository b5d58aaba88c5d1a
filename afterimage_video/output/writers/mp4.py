"""MP4 (H.264) through the ffmpeg that imageio-ffmpeg ships; cost set by the images, not the time.

A sequence holds a few distinct images shown for many frames. Each distinct
image is encoded once, as one keyframe, by one ffmpeg process that also decodes
it to check its greys (the images' processes run side by side); every later
frame is a P picture of skipped macroblocks, a copy of the last (see
:mod:`afterimage_video.output.codec.h264`). A single ffmpeg process muxes the stream,
with a keyframe at least every ``keyframe_seconds`` for seeking, into the MP4
without re-encoding, and in the same run decodes a short stream that checks
the copies. Frames are exact: segment k starts on its frame of the timeline,
and every frame of a segment decodes to the same picture.

Two IDR pictures in a row (a one-frame segment, a one-frame chunk at 1 fps, a
loop starting again) differ in ``idr_pic_id`` (7.4.3): the IDRs of the stream
alternate 0 and 1, rewritten in the slice header with the picture data bit for
bit as it was. The SPS signals the lowest level whose limits the whole stream
keeps (:mod:`afterimage_video.output.codec.h264_level`), not the level x264 picked for
one picture: above 172 fps that is level 6 or more.

Profiles:

- ``browser`` (default): High profile, yuv420p, limited range, BT.709 matrix,
  faststart; plays in browsers and QuickTime. Adaptive quantisation is off, and
  each image's keyframe is decoded and checked at the probe pixels the caller
  names (the cell centres): where any decodes more than 2/255 from the image,
  the image is coded again at a lower crf until none does (see
  :func:`encode_still`), so the greys the method depends on survive at any
  square size.
- ``exact``: lossless RGB (libx264rgb, qp 0, High 4:4:4 Predictive): decoded
  pixels equal the stills, green hairline included. For analysis and archiving;
  browsers and QuickTime do not play it.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path

import numpy as np

from afterimage_video.arrays import RGB, Mask
from afterimage_video.errors import InputError, InternalError, OutputError
from afterimage_video.output.codec.h264 import (
    StillStream,
    same_parameter_sets,
    still_stream,
    with_level_idc,
)
from afterimage_video.output.codec.h264_level import (
    HIGH,
    HIGH_444,
    Level,
    StreamShape,
    h264_problem,
    level_notes,
    stream_level,
)
from afterimage_video.output.codec.still import (
    FRAMECRC_OUTPUT,
    check_decoded_copies,
    check_stream,
    chunk_lengths,
    keyframe_interval,
    stream_pieces,
)
from afterimage_video.output.codec.yuv import (
    macroblock_padding,
    padded_yuv420p,
    padded_yuv444p,
)
from afterimage_video.output.container.mux import Muxing, copy_arguments
from afterimage_video.output.export.formats import size_problem
from afterimage_video.output.export.mp4_options import LOWEST_BROWSER_CRF, Mp4Options
from afterimage_video.output.export.mp4_probes import (
    MAX_GREY_ERROR,
    allowed_error,
    crf_steps,
    lowered_crf_note,
    probe_error,
)
from afterimage_video.output.ffmpeg.encoders import quiet_ffmpeg, raw_frames
from afterimage_video.output.ffmpeg.piping import run_fed, run_ffmpeg, run_on_piped_inputs
from afterimage_video.output.timing.framerate import fps_text
from afterimage_video.output.timing.timeline import Timeline

# Memory per pixel of one more keyframe encoder (and its decoder) in an ffmpeg run,
# measured at 3840 x 2160 with one thread: 160 MB for one, 265 MB for two. Images are
# coded together in one run while their sum stays under the budget.
ENCODER_BYTES_PER_PIXEL = 14
ENCODER_MEMORY_BUDGET = 320 * 2**20


def check_size(width: int, height: int, options: Mp4Options, fps: Fraction | None = None) -> None:
    problem = size_problem("mp4", options.profile, width, height)
    if problem is None and fps is not None:
        problem = h264_problem(width, height, fps)
    if problem is not None:
        raise InputError(problem)


# stitchable: parameter sets that do not depend on the crf, so images coded at different
# crfs (see encode_still) still share one SPS and PPS and so one MP4 track.
COMMON_PARAMS = (
    "bframes=0:stitchable=1:repeat-headers=1:aud=1:threads=1:colorprim=bt709:transfer=iec61966-2-1"
)


def encoder_arguments(options: Mp4Options, crop: tuple[int, int] = (0, 0)) -> list[str]:
    """x264's settings for a profile; the input is rgb24 (exact) or yuv420p (browser) frames.

    `crop` is (right, bottom): padding columns and rows of the input that the
    stream marks as cropped, so that players show the picture without them.
    """
    if options.profile == "exact":
        # Lossless RGB: no colour conversion, so every pixel survives as it is.
        lossless = ["-c:v", "libx264rgb", "-preset", options.preset, "-qp", "0"]
        return [*lossless, "-pix_fmt", "rgb24", "-x264-params", COMMON_PARAMS]
    full = options.profile == "browser-444"  # chroma at full resolution
    params = f"{COMMON_PARAMS}:colormatrix=bt709:aq-mode=0:mbtree=0:rc-lookahead=0"
    if crop != (0, 0):
        params += f":crop-rect=0,0,{crop[0]},{crop[1]}"
    return [
        "-c:v",
        "libx264",
        "-preset",
        options.preset,
        "-crf",
        f"{options.crf:g}",
        "-profile:v",
        "high444" if full else "high",
        "-pix_fmt",
        "yuv444p" if full else "yuv420p",
        "-color_range",
        "tv",
        "-x264-params",
        params,
    ]


def encode_frames(
    frames: bytes,
    pix_fmt: str,
    size: tuple[int, int],
    count: int,
    fps: Fraction,
    options: Mp4Options,
    crop: tuple[int, int] = (0, 0),
) -> bytes:
    """`count` raw frames through x264, as an Annex B stream."""
    command = [*quiet_ffmpeg(), *raw_frames(pix_fmt, *size, fps), "-i", "-"]
    command += encoder_arguments(options, crop)
    command += ["-frames:v", str(count), "-f", "h264", "pipe:1"]
    return run_ffmpeg(command, frames, "encoding")


@dataclass(frozen=True)
class EncodedStill:
    """One image's two pictures, and the crf they were coded at (None: lossless)."""

    stream: StillStream
    crf: float | None
    grey_error: float  # the largest decoded deviation at the probes, in 1/255
    allowed: float = MAX_GREY_ERROR  # the most it may be: MAX_COLOUR_ERROR for colours


def encode_still(
    image: RGB, fps: Fraction, options: Mp4Options, probes: Mask | None = None
) -> EncodedStill:
    """One image's keyframe (see :func:`encode_keyframes`), parsed for copying."""
    return encode_group([image], fps, options, probes)[0]


def encode_group(
    images: Sequence[RGB], fps: Fraction, options: Mp4Options, probes: Mask | None = None
) -> list[EncodedStill]:
    """An IDR picture of each image, parsed for copying: every later frame of an image is a
    P picture of skipped macroblocks (:func:`afterimage_video.output.codec.h264.skip_slice`).

    The browser profile's keyframes are decoded in the same ffmpeg run, which
    shows what every player will show. Where a probe pixel decodes more than
    MAX_GREY_ERROR from its image (sharp blur bands next to a cell centre cost
    bits: small squares at the default crf), that image's keyframe is coded
    again at a lower crf, CRF_STEP at a time down to LOWEST_BROWSER_CRF (not 0:
    see there); the crf used is returned, for the manifest (``crf_used``) and
    a note to the user. The check reads only the probe pixels of a picture
    decoded anyway, so it costs next to nothing when the first crf passes.
    """
    height, width = images[0].shape[:2]
    if options.profile == "exact":
        rgb = [_rgb_bytes(image) for image in images]
        exact = KeyframeRun("rgb24", (width, height), fps, options, (0, 0), False)
        coded = encode_keyframes(rgb, exact)
        return [EncodedStill(still_stream(stream), None, 0.0) for stream, _ in coded]
    ys, xs = np.nonzero(probes) if probes is not None else (np.zeros(0, int), np.zeros(0, int))
    crop = macroblock_padding(width, height)
    size = (width + crop[0], height + crop[1])
    full = options.profile == "browser-444"
    layout, pix_fmt = ("444", "yuv444p") if full else ("420", "yuv420p")
    convert = padded_yuv444p if full else padded_yuv420p
    sources = [_once(convert, image) for image in images]  # kept for a retry
    stills: dict[int, EncodedStill] = {}
    pending = list(range(len(images)))
    # High 4:4:4 Predictive codes crf 0 losslessly (in Y'CbCr), which browser-444's decoders
    # take: its last step is 0, where only the colour conversion's own rounding is left.
    for crf in crf_steps(options.crf, 0.0 if full else LOWEST_BROWSER_CRF):
        attempt = replace(options, crf=crf)
        frames = [sources[index] for index in pending]
        coded = encode_keyframes(frames, KeyframeRun(pix_fmt, size, fps, attempt, crop, True))
        for index, (stream, decoded) in zip(pending, coded, strict=True):
            error = probe_error(decoded, (width, height), images[index], ys, xs, layout)
            allowed = allowed_error(images[index], ys, xs)
            stills[index] = EncodedStill(still_stream(stream), crf, error, allowed)
        pending = [index for index in pending if stills[index].grey_error > stills[index].allowed]
        if not pending:
            break
    return [stills[index] for index in range(len(images))]


def _rgb_bytes(image: RGB) -> Callable[[], bytes]:
    return lambda: np.ascontiguousarray(image).tobytes()


def _once(convert: Callable[[RGB], bytes], image: RGB) -> Callable[[], bytes]:
    """The image converted when first asked for, and the same bytes after."""
    made: list[bytes] = []

    def make() -> bytes:
        if not made:
            made.append(convert(image))
        return made[0]

    return make


@dataclass(frozen=True)
class KeyframeRun:
    """How an ffmpeg run codes its raw frames as keyframes, and whether it decodes them."""

    pix_fmt: str
    size: tuple[int, int]  # the coded size, padding included
    fps: Fraction
    options: Mp4Options
    crop: tuple[int, int]  # (right, bottom): the padding that players crop away
    decode: bool

    def command(self, inputs: Sequence[str], folder: Path) -> list[str]:
        """The run over `inputs`, its streams and pictures written into `folder`."""
        command = quiet_ffmpeg()
        # One thread for each decoder and the filter graph: each decodes one picture, and
        # starting threads for it took longer than the decoding (a fifth of the run).
        command += ["-filter_complex_threads", "1"] if self.decode else []
        for source in inputs:
            command += [*raw_frames(self.pix_fmt, *self.size, self.fps), "-i", source]
        coding = [*encoder_arguments(self.options, self.crop), "-frames:v", "1", "-f", "h264"]
        for index in range(len(inputs)):
            command += ["-map", f"{index}:v", *coding, "-y", str(folder / f"{index}.h264")]
        if self.decode:
            command += [a for i in range(len(inputs)) for a in ("-threads", "1", "-dec", f"{i}:0")]
            graph = ";".join(f"[dec:{index}]null[decoded{index}]" for index in range(len(inputs)))
            command += ["-filter_complex", graph]
            for index in range(len(inputs)):
                command += ["-map", f"[decoded{index}]", "-fps_mode", "passthrough"]
                command += ["-frames:v", "1", "-f", "rawvideo", "-pix_fmt", self.pix_fmt]
                command += ["-y", str(folder / f"{index}.yuv")]
        return command


def encode_keyframes(
    frames: Sequence[Callable[[], bytes]], run: KeyframeRun
) -> list[tuple[bytes, bytes]]:
    """Each raw frame (made by its function) through x264 as one keyframe (Annex B), all in
    one ffmpeg run (each encoder runs in a thread of its own); if the run decodes, also the
    picture a player decodes from each, as raw yuv420p (else empty).

    A loopback decoder (``-dec``) decodes an encoder's output as it is written,
    cropped as players crop it. The frames go in through pipes, each made while
    ffmpeg starts (see piping.run_on_piped_inputs); the streams and pictures come
    out as files in a temporary folder: one pipe could carry only one.
    """
    width, height = run.size[0] - run.crop[0], run.size[1] - run.crop[1]
    count = len(frames)
    with tempfile.TemporaryDirectory(prefix="afterimage-") as name:
        folder = Path(name)
        command = run_on_piped_inputs(
            lambda inputs: run.command(inputs, folder), frames, "encoding"
        )
        streams = [(folder / f"{index}.h264").read_bytes() for index in range(count)]
        decoded = [
            (folder / f"{index}.yuv").read_bytes() if run.decode else b"" for index in range(count)
        ]
    planes = 3 if run.pix_fmt == "yuv444p" else 3 / 2
    for picture in decoded if run.decode else ():
        if len(picture) != int(width * height * planes):
            message = f"a decoded keyframe has {len(picture)} bytes, not a {width}x{height} picture"
            raise InternalError(message, command)
    return list(zip(streams, decoded, strict=True))


# The decoder stops at the first error: a slice it cannot read would otherwise be concealed
# by copying the last picture, which is just what a good copy looks like.
STRICT_DECODING = ("-err_detect", "explode")


def check_repeats(streams: Sequence[StillStream]) -> None:
    """Decode the images' check frames (still.check_stream) on their own and check them (see
    mux_mp4, which does this in the run that muxes)."""
    command = [*quiet_ffmpeg(), "-xerror", *STRICT_DECODING]
    command += ["-f", "h264", "-i", "pipe:0", *FRAMECRC_OUTPUT, "pipe:1"]
    data = check_stream(streams)
    framecrc = run_ffmpeg(command, data, "checking the repeated frames").decode()
    check_decoded_copies(framecrc, len(streams), command, "x264")


def images_per_run(width: int, height: int) -> int:
    """How many images one ffmpeg run codes side by side, by memory."""
    return max(1, ENCODER_MEMORY_BUDGET // max(1, width * height * ENCODER_BYTES_PER_PIXEL))


def encode_stills(
    images: Mapping[str, RGB], fps: Fraction, options: Mp4Options, probes: Mask | None = None
) -> dict[str, EncodedStill]:
    names = list(images)
    first = images[names[0]]
    per_run = images_per_run(first.shape[1], first.shape[0])
    encoded: list[EncodedStill] = []
    for start in range(0, len(names), per_run):
        group = [images[name] for name in names[start : start + per_run]]
        encoded += encode_group(group, fps, options, probes)
    if any(still.crf == 0 for still in encoded) and any(still.crf != 0 for still in encoded):
        # Lossless pictures have parameter sets of their own (the transform bypass): every
        # image is then coded losslessly, so that the stream has one.
        lossless = replace(options, crf=0.0)
        encoded = [
            still
            for start in range(0, len(names), per_run)
            for still in encode_group(
                [images[name] for name in names[start : start + per_run]], fps, lossless, probes
            )
        ]
    for name, still in zip(names, encoded, strict=True):
        if still.grey_error > still.allowed:
            message = (
                f"{name}: decoded values stray {still.grey_error:.1f}/255 from the image even at"
                f" crf {still.crf:g}; use --profile exact"
                + (
                    " (or, for colour with small squares, --profile browser-444)"
                    if options.profile == "browser"
                    else ""
                )
            )
            raise OutputError(message)
    streams = [still.stream for still in encoded]
    if not same_parameter_sets(streams):
        message = "x264 gave the images different parameter sets; cannot join them"
        raise InternalError(message)
    return dict(zip(names, encoded, strict=True))


@dataclass(frozen=True)
class Mp4Video:
    """A sequence coded and checked, ready to be muxed: each image's stills, and the timeline."""

    stills: Mapping[str, EncodedStill]
    timeline: Timeline
    options: Mp4Options
    level: Level | None = None  # the level signalled; None: as the encoder wrote it

    @property
    def crfs(self) -> dict[str, float]:
        """The crf each image was coded at (browser profile; empty for exact)."""
        return {name: s.crf for name, s in self.stills.items() if s.crf is not None}

    def notes(self) -> tuple[str, ...]:
        """A line for every image coded at a lower crf than asked, and why; one for a level
        that few decoders take."""
        crfs = tuple(
            lowered_crf_note(name, crf, self.options.crf, self.stills[name].allowed)
            for name, crf in self.crfs.items()
            if crf != self.options.crf
        )
        return crfs + level_notes(self.level, self.timeline.fps)


def access_unit_runs(
    stills: Mapping[str, StillStream], timeline: Timeline, longest: int
) -> tuple[tuple[int, int], ...]:
    """(bytes, count) of the stream's access units in order, as still.stream_pieces writes
    them (an IDR counted at its longer number, 1; a repeat at its longest frame_num)."""
    first = next(iter(stills.values()))
    idr = {name: len(stream.numbered_idr(1)) for name, stream in stills.items()}
    repeat = {name: max(map(len, stream.repeats())) for name, stream in stills.items()}
    runs: list[tuple[int, int]] = []
    for segment in timeline.segments:
        for length in chunk_lengths(segment.frame_count, longest):
            runs.append((idr[segment.image], 1))
            if length > 1:
                runs.append((repeat[segment.image], length - 1))
    parameter_sets = len(first.sps) + len(first.pps)
    runs[0] = (runs[0][0] + parameter_sets, 1)
    return tuple(runs)


def signalled_level(
    stills: Mapping[str, EncodedStill],
    timeline: Timeline,
    options: Mp4Options,
    size: tuple[int, int],
) -> tuple[dict[str, EncodedStill], Level]:
    """The stills with the level that the whole stream keeps written into their SPS."""
    streams = {name: still.stream for name, still in stills.items()}
    first = next(iter(streams.values()))
    runs = access_unit_runs(
        streams, timeline, keyframe_interval(options.keyframe_seconds, timeline.fps)
    )
    shape = StreamShape(
        *size,
        timeline.fps,
        HIGH_444 if options.profile in ("exact", "browser-444") else HIGH,
        first.facts.reference_frames,
        runs[0][0],
        max(run[0] for run in runs[1:]) if len(runs) > 1 else 0,
        runs,
    )
    level = stream_level(shape)
    if level is None:
        message = (
            "no H.264 level holds this stream: its pictures are too many bytes for its rate;"
            " give a higher --crf or a lower --fps, or write .mov, .mkv or --profile hevc"
        )
        raise OutputError(message)
    sps = with_level_idc(first.sps, level.idc)
    leveled = {name: replace(s, stream=replace(s.stream, sps=sps)) for name, s in stills.items()}
    return leveled, level


def encode_video(
    images: Mapping[str, RGB],
    timeline: Timeline,
    options: Mp4Options,
    probes: Mask | None = None,
) -> Mp4Video:
    """Code every image the timeline shows; `probes` marks pixels whose grey must survive."""
    used = {name: images[name] for name in timeline.images}
    first = next(iter(used.values()))
    size = (first.shape[1], first.shape[0])
    check_size(*size, options, timeline.fps)
    if probes is not None and probes.shape != first.shape[:2]:
        message = f"probe mask {probes.shape} does not match the images {first.shape[:2]}"
        raise ValueError(message)  # the caller's mistake: export.py makes it from the images
    coded = encode_stills(used, timeline.fps, options, probes)
    stills, level = signalled_level(coded, timeline, options, size)
    return Mp4Video(stills, timeline, options, level)


@dataclass(frozen=True)
class RepeatCheck:
    """Files of the check that a muxing run decodes besides: the stream in, its framecrc out."""

    stream: Path
    framecrc: Path


def mux_command(
    path: Path, fps: Fraction, timecode: str | None = None, check: RepeatCheck | None = None
) -> list[str]:
    """Raw H.264 from stdin into the MP4, timed by container.mux's rule; and, where `check`
    names one, a second input decoded strictly to its framecrc in the same run."""
    command = [*quiet_ffmpeg(), "-y"]
    if check is not None:
        command.append("-xerror")
    command += ["-f", "h264", "-framerate", fps_text(fps), "-i", "pipe:0"]
    if check is not None:
        command += [*STRICT_DECODING, "-f", "h264", "-i", str(check.stream)]
    command += copy_arguments(fps, Muxing("mp4", timecode, faststart=True))
    command.append(str(path))
    if check is not None:
        command += ["-map", "1:v", *FRAMECRC_OUTPUT, "-y", str(check.framecrc)]
    return command


def mux_mp4(path: Path, video: Mp4Video) -> None:
    """Write a coded sequence to `path` (a temporary name: see atomic.write_all), checking in
    the same ffmpeg run that each image's repeat frame copies it (see check_repeats): one
    process fewer than checking on its own, which at 800 x 600 costs as much as the mux."""
    fps = video.timeline.fps
    longest = keyframe_interval(video.options.keyframe_seconds, fps)
    streams = {name: still.stream for name, still in video.stills.items()}
    with tempfile.TemporaryDirectory(prefix="afterimage-") as name:
        check = RepeatCheck(Path(name) / "check.h264", Path(name) / "check.framecrc")
        check.stream.write_bytes(check_stream(list(streams.values())))
        command = mux_command(path, fps, video.options.timecode, check)
        doing = "muxing and checking the repeated frames"
        pieces = stream_pieces(streams, video.timeline, longest)
        run_fed(command, lambda stdin: stdin.writelines(pieces), path, doing)
        framecrc = check.framecrc.read_text()
    check_decoded_copies(framecrc, len(streams), command, "x264")


def write_mp4(
    path: Path,
    images: Mapping[str, RGB],
    timeline: Timeline,
    options: Mp4Options,
    probes: Mask | None = None,
) -> None:
    """Code and write the sequence to `path` in one go."""
    mux_mp4(path, encode_video(images, timeline, options, probes))


def mp4_writer(video: Mp4Video) -> Callable[[Path], None]:
    """A writer for :func:`~afterimage_video.output.export.atomic.write_all`; coded beforehand."""

    def write(path: Path) -> None:
        mux_mp4(path, video)

    return write
