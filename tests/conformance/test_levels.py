"""The H.264 level tables (output/codec/h264_level.py) against the standard's own informative
tables (A.3.4's Table A-6 of frame rates, A.3.5's Table A-7 of DPB frames), and the level
rule run for every rate and a sweep of the sizes the tool accepts."""

from __future__ import annotations

from fractions import Fraction

import pytest

from afterimage_video.limits import MAX_FPS, MAX_SIDE, MIN_SIDE
from afterimage_video.output.codec import h264_level
from afterimage_video.output.timing.framerate import NTSC_NAMES

NAMES = {level.name: level for level in h264_level.LEVELS}
# Table A-6: (width, height, level, the largest frame rate), rounded to 0.1 as there.
TABLE_A6 = [
    (320, 240, "2.2", 67.5), (320, 240, "3", 135.0), (320, 240, "3.1", 172.0),
    (800, 600, "3.1", 56.8), (800, 600, "4", 129.3), (800, 600, "4.2", 172.0),
    (1280, 720, "3.1", 30.0), (1280, 720, "3.2", 60.0), (1280, 720, "4.2", 145.1),
    (1280, 720, "5", 163.8), (1920, 1088, "4", 30.1), (1920, 1088, "4.2", 64.0),
    (1920, 1088, "5.1", 120.5), (1920, 1088, "5.2", 172.0), (1920, 1088, "6", 300.0),
    (3840, 2160, "5.1", 30.3), (3840, 2160, "5.2", 64.0), (3840, 2160, "6", 128.9),
    (3840, 2160, "6.1", 257.9), (3840, 2160, "6.2", 300.0), (8192, 4320, "6", 30.2),
    (8192, 4320, "6.1", 60.4), (8192, 4320, "6.2", 120.9),
]  # fmt: skip
# Table A-7: (width, height, level, the most frames the DPB holds).
TABLE_A7 = [
    (320, 240, "1.1", 3), (352, 288, "2.1", 12), (640, 480, "3", 6), (800, 600, "3.1", 9),
    (1280, 720, "3.1", 5), (1280, 720, "4.2", 9), (1920, 1088, "4", 4), (800, 600, "6", 16),
]  # fmt: skip
RATES = [Fraction(fps) for fps in range(1, MAX_FPS + 1)] + sorted(set(NTSC_NAMES.values()))
SIZES = [
    (16, 16), (136, 96), (800, 600), (1920, 1080), (3840, 2160), (4096, 2160), (7680, 4320),
    (8192, 4320), (8192, 4352), (8192, 4368), (8192, 8192), (8192, 16), (16, 8192),
]  # fmt: skip


@pytest.mark.parametrize(("width", "height", "name", "rate"), TABLE_A6)
def test_the_largest_frame_rates_are_table_a6s(
    width: int, height: int, name: str, rate: float
) -> None:
    columns, rows = h264_level.macroblocks(width, height)
    interval = h264_level.shortest_interval(NAMES[name], columns * rows)
    assert round(float(1 / interval), 1) == rate


@pytest.mark.parametrize(("width", "height", "name", "frames"), TABLE_A7)
def test_the_dpb_holds_table_a7s_frames(width: int, height: int, name: str, frames: int) -> None:
    columns, rows = h264_level.macroblocks(width, height)
    level = NAMES[name]
    assert h264_level.picture_problem(level, columns, rows, frames) is None
    assert h264_level.picture_problem(level, columns, rows, frames + 1) is not None


def check_rate_and_size(width: int, height: int, fps: Fraction) -> None:
    problem = h264_level.h264_problem(width, height, fps)
    level = h264_level.lowest_level(width, height, fps)
    if fps > 172:
        assert problem is not None and "--profile hevc" in problem
        return
    if level is None:
        assert problem is not None and f"size {width}x{height}" in problem
        return
    assert problem is None
    columns, rows = h264_level.macroblocks(width, height)
    # The level's own limits hold, as A.3.2 states them, and the level below breaks one.
    assert columns * rows <= level.max_fs
    assert max(columns, rows) ** 2 <= 8 * level.max_fs
    assert 1 / fps >= max(Fraction(columns * rows, level.max_mbps), level.fr)
    below = [lv for lv in h264_level.LEVELS if lv.idc != 9 and lv.idc < level.idc]
    shape = h264_level.StreamShape(width, height, fps)
    assert all(h264_level.level_problem(lower, shape) is not None for lower in below)


def test_every_rate_at_the_sizes_that_bound_the_levels() -> None:
    for width, height in SIZES:
        for fps in RATES:
            check_rate_and_size(width, height, fps)


@pytest.mark.parametrize(("fps", "step"), [(Fraction(172), 1), (Fraction(1), 16)])
def test_every_width_and_every_height_at_a_rate(fps: Fraction, step: int) -> None:
    # Every side at the highest rate H.264 takes; at 1 fps, where the sizes alone bind,
    # every whole number of macroblocks.
    for side in range(MIN_SIDE, MAX_SIDE + 1, step):
        for width, height in ((side, MIN_SIDE), (MIN_SIDE, side), (side, side)):
            check_rate_and_size(width, height, fps)


def test_level_6_is_needed_above_172_fps_and_for_large_pictures_at_high_rates() -> None:
    assert h264_level.lowest_level(136, 96, Fraction(172)) == NAMES["1.3"]
    assert h264_level.lowest_level(136, 96, Fraction(173)) == NAMES["6"]
    assert h264_level.lowest_level(3840, 2160, Fraction(120)) == NAMES["6"]
    assert h264_level.lowest_level(8192, 4368, Fraction(1)) is None  # 139776 macroblocks
