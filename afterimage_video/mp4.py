"""MP4 (H.264) through the ffmpeg that imageio-ffmpeg ships; cost set by the images, not the time.

A sequence holds a few distinct images shown for many frames. Each distinct
image is encoded once, as two frames (see :mod:`afterimage_video.h264`); the
stream then repeats it by copying, with a keyframe at least every
``keyframe_seconds`` for seeking, and a single ffmpeg process muxes the copies
into the MP4 without re-encoding. Frames are exact: segment k starts on its
frame of the timeline, and every frame of a segment decodes to the same picture.

Profiles:

- ``browser`` (default): High profile, yuv420p, limited range, BT.709 matrix,
  faststart; plays in browsers and QuickTime. Adaptive quantisation is off,
  so flat cell centres keep their grey (within 2/255 after decoding).
- ``exact``: lossless RGB (libx264rgb, qp 0, High 4:4:4 Predictive): decoded
  pixels equal the stills, green hairline included. For analysis and archiving;
  browsers and QuickTime do not play it.
"""

from __future__ import annotations

import math
import os
import subprocess
import tempfile
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import IO, Any

import imageio_ffmpeg
import numpy as np

from .errors import InputError, OutputError
from .h264 import StillStream, annex_b, same_parameter_sets, still_stream
from .timeline import Timeline

RGB = np.ndarray[Any, np.dtype[np.uint8]]

PROFILES = ("browser", "exact")
PRESETS = (
    "ultrafast",
    "superfast",
    "veryfast",
    "faster",
    "fast",
    "medium",
    "slow",
    "slower",
    "veryslow",
    "placebo",
)
DEFAULT_CRF = 18.0
# Encoder memory per pixel, measured at 3840 x 2160 with one thread (~300 MB);
# encoders run side by side only while their sum stays under the budget.
ENCODER_BYTES_PER_PIXEL = 36
ENCODER_MEMORY_BUDGET = 320 * 2**20


@dataclass(frozen=True)
class Mp4Options:
    profile: str = "browser"
    crf: float = DEFAULT_CRF
    preset: str = "medium"
    keyframe_seconds: Fraction = Fraction(2)

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            message = f"MP4 profile {self.profile!r} is not one of {', '.join(PROFILES)}"
            raise InputError(message)
        if not 0 <= self.crf <= 51:
            message = f"crf {self.crf:g} is outside 0..51"
            raise InputError(message)
        if self.preset not in PRESETS:
            message = f"x264 preset {self.preset!r} is not one of {', '.join(PRESETS)}"
            raise InputError(message)
        if self.keyframe_seconds <= 0:
            message = f"keyframe interval {float(self.keyframe_seconds):g} s must be more than 0"
            raise InputError(message)


def ffmpeg_exe() -> str:
    return str(imageio_ffmpeg.get_ffmpeg_exe())


def check_size(width: int, height: int, options: Mp4Options) -> None:
    if options.profile == "browser" and (width % 2 or height % 2):
        message = (
            f"size {width}x{height}: the browser MP4 profile needs an even width and"
            " height (its chroma has half the resolution); use an even size or --profile exact"
        )
        raise InputError(message)


def chunk_lengths(frames: int, longest: int) -> tuple[int, ...]:
    """Split a segment into as few chunks of at most `longest` frames as possible, evenly."""
    count = -(-frames // longest)
    base, extra = divmod(frames, count)
    return (base + 1,) * extra + (base,) * (count - extra)


def keyframe_interval(fps: int, options: Mp4Options) -> int:
    return max(1, math.floor(options.keyframe_seconds * fps))


# BT.709 luma weights. Greys map to limited-range luma with no chroma, whatever
# matrix a player assumes; the sRGB transfer tag says the values mean what the stills' do.
KR, KB = 0.2126, 0.0722
YUV_BAND_ROWS = 64  # even, so that every band holds whole 2 x 2 chroma blocks
COMMON_PARAMS = "bframes=0:repeat-headers=1:aud=1:threads=1:colorprim=bt709:transfer=iec61966-2-1"


def encoder_arguments(options: Mp4Options, crop: tuple[int, int] = (0, 0)) -> list[str]:
    """x264's settings for a profile; the input is rgb24 (exact) or yuv420p (browser) frames.

    `crop` is (right, bottom): padding columns and rows of the input that the
    stream marks as cropped, so that players show the picture without them.
    """
    if options.profile == "exact":
        # Lossless RGB: no colour conversion, so every pixel survives as it is.
        lossless = ["-c:v", "libx264rgb", "-preset", options.preset, "-qp", "0"]
        return [*lossless, "-pix_fmt", "rgb24", "-x264-params", COMMON_PARAMS]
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
        "high",
        "-pix_fmt",
        "yuv420p",
        "-color_range",
        "tv",
        "-x264-params",
        params,
    ]


def _raw_input(pix_fmt: str, width: int, height: int, fps: int) -> list[str]:
    """An ffmpeg command line up to its input: raw frames on stdin."""
    raw = ["-f", "rawvideo", "-pix_fmt", pix_fmt, "-s", f"{width}x{height}"]
    return [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", *raw, "-r", str(fps), "-i", "-"]


def _run(command: Sequence[str], data: Any, what: str) -> bytes:
    try:
        result = subprocess.run(list(command), input=data, capture_output=True, check=False)
    except OSError as error:
        message = f"cannot run ffmpeg ({command[0]}): {error.strerror}"
        raise OutputError(message) from None
    if result.returncode != 0:
        detail = result.stderr.decode(errors="replace").strip().splitlines()
        message = f"ffmpeg failed while {what}: {detail[-1] if detail else 'no message'}"
        raise OutputError(message)
    output: bytes = result.stdout
    return output


def to_yuv420p(image: RGB) -> bytes:
    """The stills' RGB as limited-range BT.709 4:2:0 planes, rounded half up.

    Computed here rather than by a scaler so that the one conversion is written
    down: luma per pixel, chroma from the mean of each 2 x 2 block (even sizes).
    Bands of rows keep the float work small even at 4K.
    """
    height = image.shape[0]
    bands = [_yuv_band(image[top : top + YUV_BAND_ROWS]) for top in range(0, height, YUV_BAND_ROWS)]
    return b"".join(b"".join(band[plane] for band in bands) for plane in range(3))


def _yuv_band(rows: RGB) -> tuple[bytes, bytes, bytes]:
    rgb = rows.astype(np.float32) / 255
    red, green, blue = rgb[:, :, 0], rgb[:, :, 1], rgb[:, :, 2]
    luma = KR * red + (1 - KR - KB) * green + KB * blue
    height, width = luma.shape

    def block_mean(plane: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        means: np.ndarray[Any, Any] = plane.reshape(height // 2, 2, width // 2, 2).mean((1, 3))
        return means

    cb = block_mean(blue - luma) / (2 * (1 - KB))
    cr = block_mean(red - luma) / (2 * (1 - KR))
    y_plane, cb_plane, cr_plane = (
        np.floor(plane + 0.5).astype(np.uint8).tobytes()
        for plane in (16 + 219 * luma, 128 + 224 * cb, 128 + 224 * cr)
    )
    return y_plane, cb_plane, cr_plane


def encode_frames(
    frames: bytes,
    pix_fmt: str,
    size: tuple[int, int],
    count: int,
    fps: int,
    options: Mp4Options,
    crop: tuple[int, int] = (0, 0),
) -> bytes:
    """`count` raw frames through x264, as an Annex B stream."""
    command = [*_raw_input(pix_fmt, size[0], size[1], fps), *encoder_arguments(options, crop)]
    command += ["-frames:v", str(count), "-f", "h264", "pipe:1"]
    return _run(command, frames, "encoding")


def decode_to_yuv420p(stream: bytes) -> bytes:
    """The stream's pictures whole: padding rows and columns kept, not cropped away."""
    command = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", "-apply_cropping", "0"]
    command += ["-f", "h264", "-i", "pipe:0", "-f", "rawvideo", "-pix_fmt", "yuv420p", "pipe:1"]
    return _run(command, stream, "decoding the keyframe")


MACROBLOCK = 16


def macroblock_padding(width: int, height: int) -> tuple[int, int]:
    """Columns and rows that make the size whole macroblocks."""
    return -width % MACROBLOCK, -height % MACROBLOCK


def padded_yuv420p(image: RGB) -> bytes:
    """The image as yuv420p planes grown to whole macroblocks by repeating their edges.

    x264 pads a frame that way itself, but then its reference holds padding the
    decoder reconstructed, not the repeated edge of the second frame's source:
    the P picture codes that difference, and deblocking carries it into the
    last visible rows, so the copies drift. Padded here, the decoded keyframe
    is whole, the P picture's source equals its reference everywhere, and the
    stream's cropping hides the padding from players.
    """
    height, width = image.shape[:2]
    right, bottom = macroblock_padding(width, height)
    planes = np.frombuffer(to_yuv420p(image), dtype=np.uint8)
    luma = planes[: width * height].reshape(height, width)
    chroma = planes[width * height :].reshape(2, height // 2, width // 2)
    luma = np.pad(luma, ((0, bottom), (0, right)), mode="edge")
    chroma = np.pad(chroma, ((0, 0), (0, bottom // 2), (0, right // 2)), mode="edge")
    return luma.tobytes() + chroma.tobytes()


def encode_still(image: RGB, fps: int, options: Mp4Options) -> StillStream:
    """An IDR picture of one image and a P picture that repeats it, parsed for copying.

    The P picture repeats its reference exactly only if it codes no residual,
    that is if its source equals the decoded IDR picture. Lossless coding gives
    that at once; lossy coding is given the decoded IDR picture itself, whole
    macroblocks with their padding (see :func:`padded_yuv420p`), as the second
    frame's source (H.264 decoding is exact, so it is x264's reference).
    """
    height, width = image.shape[:2]
    if options.profile == "exact":
        rgb = np.ascontiguousarray(image).tobytes()
        return still_stream(encode_frames(rgb * 2, "rgb24", (width, height), 2, fps, options))
    right, bottom = macroblock_padding(width, height)
    size = (width + right, height + bottom)
    source = padded_yuv420p(image)
    keyframe = encode_frames(source, "yuv420p", size, 1, fps, options, (right, bottom))
    reference = decode_to_yuv420p(keyframe)
    stream = encode_frames(source + reference, "yuv420p", size, 2, fps, options, (right, bottom))
    return still_stream(stream)


def check_repeats(streams: Sequence[StillStream]) -> None:
    """Decode each image's IDR, the encoder's P frame and one rewritten copy: one picture each.

    A P frame that leaves its reference unchanged leaves it unchanged however
    often it is repeated, so three frames an image settle it; one decoder run
    checks all the images.
    """
    frames = 3
    data = annex_b([streams[0].sps, streams[0].pps])
    data += b"".join(stream.chunk(frames, stream.repeats()) for stream in streams)
    command = [ffmpeg_exe(), "-hide_banner", "-loglevel", "error", "-f", "h264", "-i", "pipe:0"]
    command += ["-f", "framecrc", "pipe:1"]
    lines = _run(command, data, "checking the repeated frames").decode().splitlines()
    crcs = [line.rsplit(",", 1)[-1].strip() for line in lines if not line.startswith("#")]
    groups = [crcs[start : start + frames] for start in range(0, len(crcs), frames)]
    if len(crcs) != frames * len(streams) or any(len(set(group)) != 1 for group in groups):
        message = (
            "the encoder's repeat frame is not an exact copy of its image"
            f" (decoded checksums: {', '.join(crcs)})"
        )
        raise OutputError(message)


def encoder_slots(width: int, height: int, images: int) -> int:
    per_encoder = max(1, width * height * ENCODER_BYTES_PER_PIXEL)
    by_memory = max(1, ENCODER_MEMORY_BUDGET // per_encoder)
    return max(1, min(images, os.cpu_count() or 1, by_memory))


def encode_stills(
    images: Mapping[str, RGB], fps: int, options: Mp4Options
) -> dict[str, StillStream]:
    names = list(images)
    first = images[names[0]]
    slots = encoder_slots(first.shape[1], first.shape[0], len(names))
    with ThreadPoolExecutor(max_workers=slots) as pool:
        streams = list(pool.map(lambda name: encode_still(images[name], fps, options), names))
    if not same_parameter_sets(streams):
        message = "the encoder gave the images different parameter sets; cannot join them"
        raise OutputError(message)
    check_repeats(streams)
    return dict(zip(names, streams, strict=True))


def mux_command(path: Path, fps: int) -> list[str]:
    # Raw H.264 has no timestamps: frame N gets N/fps, set exactly in the
    # demuxer's time base, and the MP4 is constant frame rate.
    timestamps = f"setts=ts=round(N/({fps}*TB)):duration=round(1/({fps}*TB))"
    return [
        ffmpeg_exe(),
        "-hide_banner",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "h264",
        "-framerate",
        str(fps),
        "-i",
        "pipe:0",
        "-map",
        "0:v",
        "-c:v",
        "copy",
        "-bsf:v",
        timestamps,
        "-fflags",
        "+bitexact",
        "-movflags",
        "+faststart",
        "-f",
        "mp4",
        str(path),
    ]


def _feed(
    stdin: IO[bytes], streams: Mapping[str, StillStream], timeline: Timeline, longest: int
) -> None:
    first = next(iter(streams.values()))
    stdin.write(annex_b([first.sps, first.pps]))
    repeats = {name: stream.repeats() for name, stream in streams.items()}
    chunks: dict[tuple[str, int], bytes] = {}
    for segment in timeline.segments:
        for length in chunk_lengths(segment.frame_count, longest):
            key = (segment.image, length)
            if key not in chunks:
                chunks[key] = streams[segment.image].chunk(length, repeats[segment.image])
            stdin.write(chunks[key])


def write_mp4(
    path: Path, images: Mapping[str, RGB], timeline: Timeline, options: Mp4Options
) -> None:
    """Write the sequence to `path` (a temporary name: see atomic.write_all)."""
    used = {name: images[name] for name in timeline.images}
    first = next(iter(used.values()))
    check_size(first.shape[1], first.shape[0], options)
    streams = encode_stills(used, timeline.fps, options)
    longest = keyframe_interval(timeline.fps, options)
    with tempfile.TemporaryFile() as errors:
        process = subprocess.Popen(
            mux_command(path, timeline.fps), stdin=subprocess.PIPE, stderr=errors
        )
        try:
            stdin = process.stdin
            if stdin is None:  # cannot happen with stdin=PIPE; narrows the type
                raise OutputError("ffmpeg has no input pipe")
            try:
                _feed(stdin, streams, timeline, longest)
            finally:
                stdin.close()
            status = process.wait()
        except BrokenPipeError:
            status = process.wait()
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
        if status != 0:
            errors.seek(0)
            detail = errors.read().decode(errors="replace").strip().splitlines()
            message = f"{path}: ffmpeg failed while muxing: {detail[-1] if detail else status}"
            raise OutputError(message)


def mp4_writer(
    images: Mapping[str, RGB], timeline: Timeline, options: Mp4Options
) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        write_mp4(path, images, timeline, options)

    return write
