"""Exact frame rates: the NTSC names, fractions, cuts computed with them, and the files' rates."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from probe import counted_frames, decoded_facts, frame_rate, packet_durations

from afterimage_video.cli.main import main
from afterimage_video.errors import InputError
from afterimage_video.output.export.mp4_options import Mp4Options
from afterimage_video.output.timing.framerate import (
    drop_frame_problem,
    fps_number,
    frame_duration_ticks,
    parse_fps,
    toml_fps,
)
from afterimage_video.output.timing.timeline import Segment, Timeline, Timing, plan
from afterimage_video.output.writers.mp4 import write_mp4

NTSC_FILM = Fraction(24000, 1001)


@pytest.mark.parametrize(
    ("text", "rate"),
    [
        ("23.976", Fraction(24000, 1001)),
        ("29.97", Fraction(30000, 1001)),
        ("47.952", Fraction(48000, 1001)),
        ("59.94", Fraction(60000, 1001)),
        ("119.88", Fraction(120000, 1001)),
        ("24000/1001", Fraction(24000, 1001)),
        ("30", Fraction(30)),
        ("12.5", Fraction(25, 2)),
        ("240", Fraction(240)),
    ],
)
def test_frame_rates_parse_to_their_exact_fraction(text: str, rate: Fraction) -> None:
    assert parse_fps(text) == rate


def test_the_ntsc_names_are_not_taken_at_their_decimal_word() -> None:
    assert parse_fps("23.976") != Fraction("23.976")
    assert toml_fps(23.976) == NTSC_FILM
    assert toml_fps("24000/1001") == NTSC_FILM
    assert toml_fps(25) == 25


@pytest.mark.parametrize("text", ["0", "241", "1/0", "abc", "-24", "1e9", "24000/1", "1/3000"])
def test_rates_outside_the_range_or_not_numbers_are_refused_in_words(text: str) -> None:
    problem = parse_fps(text)
    assert isinstance(problem, str)
    assert "frame rate" in problem


def test_cuts_at_23_976_are_computed_with_the_fraction_so_long_loops_do_not_drift() -> None:
    timing = Timing(fps=NTSC_FILM, bias_seconds=Fraction(20), trigger_seconds=(Fraction(5),))
    timeline = plan(replace(timing, plays=200), 1).timeline  # 200 plays of 25 s
    for k, segment in enumerate(timeline.segments):
        seconds = Fraction(25 * (k // 2)) + (20 if k % 2 else 0)
        assert segment.first_frame == math.floor(seconds * NTSC_FILM + Fraction(1, 2))
    # Taken at its decimal word (23.976), play 172 would start a frame early.
    start = timeline.segments[2 * 171].first_frame
    assert start - math.floor(171 * 25 * Fraction("23.976") + Fraction(1, 2)) == 1


def test_frame_duration_ticks_are_whole_and_exact() -> None:
    for rate in (NTSC_FILM, Fraction(30), Fraction(61), Fraction(25, 2), Fraction(240)):
        scale, ticks = frame_duration_ticks(rate)
        assert Fraction(scale, ticks) == rate


def test_drop_frame_fits_only_29_97_and_its_multiples() -> None:
    for rate in ("29.97", "59.94", "119.88"):
        fps = parse_fps(rate)
        assert isinstance(fps, Fraction) and drop_frame_problem(fps) is None
    for rate in ("23.976", "30", "47.952", "25"):
        fps = parse_fps(rate)
        assert isinstance(fps, Fraction)
        problem = drop_frame_problem(fps)
        assert problem is not None and "29.97" in problem


def test_render_at_23_976_reads_back_as_24000_over_1001_with_the_manifests_frames(
    tmp_path: Path,
) -> None:
    out = tmp_path / "film.mp4"
    args = ["render", "--text", "hi", "--size", "160x120", "--square", "10", "--blur", "5"]
    args += ["--fps", "23.976", "--bias-seconds", "2", "--trigger-seconds", "1", "-o", str(out)]
    assert main(args) == 0
    manifest = json.loads((tmp_path / "film.json").read_text())
    assert manifest["fps_rational"] == [24000, 1001]
    assert manifest["fps"] == fps_number(NTSC_FILM) == pytest.approx(23.976, abs=1e-4)
    assert [s["first_frame"] for s in manifest["segments"]] == [0, 48]  # round(2 x 23.976)
    assert frame_rate(out) == NTSC_FILM
    assert counted_frames(out) == manifest["frame_count"] == 72
    assert packet_durations(out) == {1001}  # every frame 1001/24000 s


def _one_image_video(tmp_path: Path, fps: int) -> Path:
    """One image for 3 frames at `fps`: enough to code, check and mux at that rate."""
    grey = np.full((16, 16, 3), 90, np.uint8)
    timeline = Timeline(Fraction(fps), (Segment("bias", 0, 3),))
    out = tmp_path / f"r{fps}.mp4"
    write_mp4(out, {"bias": grey}, timeline, Mp4Options())
    return out


@pytest.mark.slow
@pytest.mark.sweep
@pytest.mark.parametrize("first", range(1, 241, 30))
def test_every_whole_rate_from_1_to_240_decodes_to_its_frame_count(
    tmp_path: Path, first: int
) -> None:
    # Rates from 106 up once failed the copy check (a decoder at its default rate dropped
    # frames), and 61 once gave a plain decoder 1,501 frames for 1,525 (uneven ticks).
    # Above 172 H.264 needs level 6, which few decoders take: refused, naming HEVC (whose
    # rates up to 240 the conformance suite decodes).
    for fps in range(first, first + 30):
        if fps > 172:
            with pytest.raises(InputError, match="--profile hevc"):
                _one_image_video(tmp_path, fps)
            assert not (tmp_path / f"r{fps}.mp4").exists()
            continue
        facts = decoded_facts(_one_image_video(tmp_path, fps))
        assert facts == (3, Fraction(fps), 1), fps


def test_drop_frame_labels_count_the_frames_that_keep_to_the_clock() -> None:
    from afterimage_video.output.timing.timecode import parse_timecode

    ntsc = Fraction(30000, 1001)
    assert parse_timecode("00:01:00;02", ntsc).frame == 1800  # 00 and 01 do not exist
    assert parse_timecode("00:10:00;00", ntsc).frame == 17982  # ten minutes of 29.97 fps
    assert parse_timecode("01:00:00;00", ntsc).frame == 107892  # an hour, to the frame
    assert parse_timecode("01:00:00:00", Fraction(24000, 1001)).frame == 86400
    assert parse_timecode("00:01:00;04", 2 * ntsc).frame == 3600  # 59.94 drops four labels
