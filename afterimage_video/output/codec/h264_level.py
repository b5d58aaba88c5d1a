"""H.264 levels (Annex A): the lowest level whose limits a stream of still pictures keeps.

x264 picks a level from the picture size and the macroblock rate alone, and
misses two rules that bind our streams: A.3 bounds the interval between two
pictures below by fR, 1/172 s for every level under 6 (1/300 s from 6.0 on),
so above 172 frames a second only levels 6, 6.1 and 6.2 fit, whatever the
size; and A.3.3 (i), (j) bound each access unit's bytes by MinCR in the High
profile (an IDR picture coded at a low crf is large). Few decoders take level
6 (OpenH264 2.3 decodes no picture of a level 6 stream that it decodes whole
when the same stream says 5.2), so H.264 above 172 fps is refused
(:func:`h264_problem`), naming HEVC, whose fR is 1/300 s at every level; a
picture too large for 5.2 at its rate still gets level 6 and a note. The
writer codes first,
then asks :func:`stream_level` for the level its stream needs and writes it
into the SPS (level_idc is a byte of its own), so that the level signalled is
the one the stream keeps: the same tables the conformance tests check it with.

Only frames (frame_mbs_only), High (100) and High 4:4:4 Predictive (244): the
profiles written here. For High profiles level 1b is level_idc 9.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from fractions import Fraction

HIGH = 100
HIGH_444 = 244
# Table A-2: cpbBrVclFactor by profile (MaxBR and MaxCPB are in units of it).
CPB_FACTOR = {HIGH: 1250, HIGH_444: 4000}
# Profiles whose access units A.3.3 (i) and (j) bound by MinCR (not High 4:4:4: NOTE 3, 4).
MIN_CR_PROFILES = (HIGH,)
MACROBLOCK = 16
RAW_MACROBLOCK_BYTES = 384  # A.3.3 (i), (j): a 4:2:0 8-bit macroblock, 256 + 2 x 64


@dataclass(frozen=True)
class Level:
    """One row of Table A-1."""

    name: str
    idc: int  # level_idc in the SPS of a High profile
    max_mbps: int  # macroblocks a second
    max_fs: int  # macroblocks a frame
    max_dpb_mbs: int
    max_br: int  # in cpbBrVclFactor bits a second
    max_cpb: int  # in cpbBrVclFactor bits
    min_cr: int

    @property
    def fr(self) -> Fraction:
        """A.3: the shortest interval between two frames, whatever their size."""
        return Fraction(1, 300) if self.idc >= 60 else Fraction(1, 172)


# Table A-1 (H.264 (08/2021)): level, MaxMBPS, MaxFS, MaxDpbMbs, MaxBR, MaxCPB, MinCR.
LEVELS = tuple(
    Level(*row)
    for row in (
        ("1", 10, 1485, 99, 396, 64, 175, 2),
        ("1b", 9, 1485, 99, 396, 128, 350, 2),
        ("1.1", 11, 3000, 396, 900, 192, 500, 2),
        ("1.2", 12, 6000, 396, 2376, 384, 1000, 2),
        ("1.3", 13, 11880, 396, 2376, 768, 2000, 2),
        ("2", 20, 11880, 396, 2376, 2000, 2000, 2),
        ("2.1", 21, 19800, 792, 4752, 4000, 4000, 2),
        ("2.2", 22, 20250, 1620, 8100, 4000, 4000, 2),
        ("3", 30, 40500, 1620, 8100, 10000, 10000, 2),
        ("3.1", 31, 108000, 3600, 18000, 14000, 14000, 4),
        ("3.2", 32, 216000, 5120, 20480, 20000, 20000, 4),
        ("4", 40, 245760, 8192, 32768, 20000, 25000, 4),
        ("4.1", 41, 245760, 8192, 32768, 50000, 62500, 2),
        ("4.2", 42, 522240, 8704, 34816, 50000, 62500, 2),
        ("5", 50, 589824, 22080, 110400, 135000, 135000, 2),
        ("5.1", 51, 983040, 36864, 184320, 240000, 240000, 2),
        ("5.2", 52, 2073600, 36864, 184320, 240000, 240000, 2),
        ("6", 60, 4177920, 139264, 696320, 240000, 240000, 2),
        ("6.1", 61, 8355840, 139264, 696320, 480000, 480000, 2),
        ("6.2", 62, 16711680, 139264, 696320, 800000, 800000, 2),
    )
)
HIGHEST = LEVELS[-1]
BY_IDC = {level.idc: level for level in LEVELS}


def macroblocks(width: int, height: int) -> tuple[int, int]:
    """PicWidthInMbs and FrameHeightInMbs of a picture (coded size: whole macroblocks)."""
    return -(-width // MACROBLOCK), -(-height // MACROBLOCK)


def picture_problem(level: Level, width_mbs: int, height_mbs: int, dpb_frames: int) -> str | None:
    """A.3.2 (c) to (f): the frame size, each side, and the decoded picture buffer."""
    frame = width_mbs * height_mbs
    if frame > level.max_fs:
        return f"{frame} macroblocks a picture, more than level {level.name}'s {level.max_fs}"
    side = math.isqrt(8 * level.max_fs)  # Sqrt(MaxFS * 8), compared with whole numbers
    if max(width_mbs, height_mbs) > side:
        return f"a side of {max(width_mbs, height_mbs)} macroblocks, more than {side}"
    if dpb_frames > min(level.max_dpb_mbs // frame, 16):
        return f"{dpb_frames} frames in the DPB, more than level {level.name} holds"
    return None


def shortest_interval(level: Level, picture_mbs: int) -> Fraction:
    """A.3.2 (a), (b): Max(PicSizeInMbs / MaxMBPS, fR) seconds between two frames."""
    return max(Fraction(picture_mbs, level.max_mbps), level.fr)


def rate_problem(level: Level, picture_mbs: int, fps: Fraction) -> str | None:
    interval = shortest_interval(level, picture_mbs)
    if 1 / Fraction(fps) >= interval:
        return None
    return f"level {level.name} shows at most {float(1 / interval):g} such frames a second"


def access_unit_limits(level: Level, picture_mbs: int, fps: Fraction) -> tuple[Fraction, Fraction]:
    """A.3.3 (i), (j) in bytes: the first access unit's bound (no initial removal delay is
    counted: our streams carry no buffering period), and every later one's at `fps`."""
    macroblocks_first: Fraction = max(Fraction(picture_mbs), level.fr * level.max_mbps)
    first = RAW_MACROBLOCK_BYTES * macroblocks_first / level.min_cr
    later = RAW_MACROBLOCK_BYTES * Fraction(level.max_mbps) / Fraction(fps) / level.min_cr
    return first, later


def cpb(level: Level, profile_idc: int) -> tuple[int, int]:
    """E.2.2's inferred BitRate (bits a second) and CpbSize (bits) at the level, A.3.3 (g)."""
    factor = CPB_FACTOR[profile_idc]
    return factor * level.max_br, factor * level.max_cpb


def cpb_excess(access_unit_bits: Iterable[tuple[int, int]], bit_rate: int, fps: Fraction) -> float:
    """The most bits that any run of consecutive access units holds beyond what arrives at
    `bit_rate` while they play: a hypothetical decoder's buffer must hold that much.

    Given as (bits, count) runs of equal access units, so that a chunk's repeats
    are one term: a run of k access units of b bits arriving in k/fps seconds.
    The largest sum of (b - bit_rate / fps) over consecutive units (Kadane's),
    per run in one step: within a run it is largest at the run's first unit or
    its last.
    """
    drain = Fraction(bit_rate) / Fraction(fps)
    best = ending = Fraction(-(10**18))
    for bits, count in access_unit_bits:
        step = bits - drain
        first = max(ending + step, step)
        last = max(first + (count - 1) * step, step) if count > 1 else first
        best = max(best, first, last)
        ending = last
    return float(best)


@dataclass(frozen=True)
class StreamShape:
    """What a level depends on in a stream: its picture, rate, buffer and access units."""

    width: int
    height: int
    fps: Fraction
    profile_idc: int = HIGH
    dpb_frames: int = 1  # max_dec_frame_buffering
    first_bytes: int = 0  # access unit 0
    largest_bytes: int = 0  # the largest later access unit
    runs: tuple[tuple[int, int], ...] = ()  # (bytes, count) of the access units in order


def level_problem(level: Level, shape: StreamShape) -> str | None:
    """Why a stream of `shape` does not keep `level`'s limits; None if it does."""
    width_mbs, height_mbs = macroblocks(shape.width, shape.height)
    frame = width_mbs * height_mbs
    problem = picture_problem(level, width_mbs, height_mbs, shape.dpb_frames)
    problem = problem or rate_problem(level, frame, shape.fps)
    if problem is None and shape.profile_idc in MIN_CR_PROFILES:
        first, later = access_unit_limits(level, frame, shape.fps)
        if shape.first_bytes > first or shape.largest_bytes > later:
            size = max(shape.first_bytes, shape.largest_bytes)
            problem = f"an access unit of {size} bytes, more than MinCR allows at {level.name}"
    if problem is None and shape.runs:
        bit_rate, cpb_size = cpb(level, shape.profile_idc)
        bits = tuple((8 * size, count) for size, count in shape.runs)
        if cpb_excess(bits, bit_rate, shape.fps) > cpb_size:
            problem = f"more bits at once than level {level.name}'s buffer holds"
    return problem


def stream_level(shape: StreamShape) -> Level | None:
    """The lowest level whose limits the stream keeps; None if no level's do."""
    return next((level for level in LEVELS if level_problem(level, shape) is None), None)


def lowest_level(width: int, height: int, fps: Fraction, dpb_frames: int = 1) -> Level | None:
    """The lowest level for pictures of a size at a rate (before their bytes are known)."""
    return stream_level(StreamShape(width, height, Fraction(fps), dpb_frames=dpb_frames))


LEVEL_5_RATE = 172  # A.3: fR = 1/172 s below level 6


def h264_limit(width: int, height: int, fps: Fraction) -> str | None:
    """Which limit H.264 at this size and rate is beyond, in words; None if none."""
    if fps > LEVEL_5_RATE:
        return (
            f"{float(fps):g} fps: H.264 allows at most {LEVEL_5_RATE} frames a second below"
            " level 6 (A.3's fR = 1/172 s), and few decoders take level 6 (OpenH264 decodes"
            " none of it)"
        )
    if lowest_level(width, height, fps) is None:
        return (
            f"size {width}x{height} at {float(fps):g} fps: H.264's highest level (6.2) decodes"
            f" at most {HIGHEST.max_fs} macroblocks a picture and {HIGHEST.max_mbps} a second"
        )
    return None


def h264_problem(width: int, height: int, fps: Fraction) -> str | None:
    """Why an H.264 output at this size and rate is refused, and what to use; None if not."""
    limit = h264_limit(width, height, fps)
    if limit is None:
        return None
    if fps > LEVEL_5_RATE:
        return f"{limit}; use --profile hevc (300 fps at every level), or .mov or .mkv"
    return f"{limit}; give a smaller --size or --fps, or write .mov (ProRes) or .mkv"


def level_notes(level: Level | None, fps: Fraction) -> tuple[str, ...]:
    """A note for a level that few decoders take (a large picture at a high rate)."""
    if level is None or level.idc < 60:
        return ()
    return (
        f"H.264 level {level.name}: this size at {float(fps):g} fps needs level 6 or more,"
        " which few decoders take (OpenH264 decodes none of it; ffmpeg does);"
        " --profile hevc needs a lower level",
    )
