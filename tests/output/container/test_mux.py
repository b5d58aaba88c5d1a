"""Every writer times its frames by container.mux's one rule: frame N at N / fps, lasting 1 / fps,
each rounded to the nearest tick of the file's time base, halves up. Held here to what Debian's
ffprobe reads from an MP4 (H.264 and HEVC), a .mov and a .mkv, at NTSC and odd rates."""

from __future__ import annotations

import math
import subprocess
from fractions import Fraction
from pathlib import Path

import pytest
from probe import ffprobe_exe

from afterimage_video.cli.main import main
from afterimage_video.output.container.mux import frame_tick, frame_timestamps

CASES = [("browser.mp4", []), ("hevc.mp4", ["--profile", "hevc"]), ("prores.mov", [])]
CASES += [("archive.mkv", [])]


def packets(path: Path) -> tuple[Fraction, list[tuple[int, int]]]:
    """The video stream's time base, and each packet's (pts, duration) in it, in order."""
    command = [ffprobe_exe(), "-v", "error", "-select_streams", "v:0", "-of", "csv=p=0"]
    command += ["-show_entries", "stream=time_base", str(path)]
    base = subprocess.run(command, capture_output=True, text=True, check=True).stdout.strip()
    command = [ffprobe_exe(), "-v", "error", "-select_streams", "v:0", "-of", "csv=p=0"]
    command += ["-show_entries", "packet=pts,duration", str(path)]
    lines = subprocess.run(command, capture_output=True, text=True, check=True).stdout.split()
    found = [tuple(int(value) for value in line.split(",")[:2]) for line in lines]
    return Fraction(base), sorted(found)  # type: ignore[arg-type]


def test_the_rule_rounds_halves_up_and_spells_itself_for_ffmpeg() -> None:
    # 25 fps in milliseconds: 40 ms exactly; 24000/1001 in ms: 41.708..., so frame 1 is 42.
    assert [frame_tick(n, Fraction(25), 1000) for n in range(3)] == [0, 40, 80]
    assert [frame_tick(n, Fraction(24000, 1001), 1000) for n in range(4)] == [0, 42, 83, 125]
    assert frame_tick(1, Fraction(80), 1000) == 13  # 12.5 ms: half up
    assert frame_timestamps(Fraction(24000, 1001)) == (
        "setts=ts=round(N/((24000/1001)*TB)):duration=round(1/((24000/1001)*TB))"
    )


@pytest.mark.slow
@pytest.mark.parametrize("fps", ["24000/1001", "61"])
@pytest.mark.parametrize(("name", "extra"), CASES, ids=[name for name, _ in CASES])
def test_every_container_times_every_frame_by_the_one_rule(
    tmp_path: Path, fps: str, name: str, extra: list[str]
) -> None:
    out = tmp_path / name
    args = ["render", "--text", "hi", "--size", "160x120", "--square", "10", "--blur", "7"]
    args += ["--fps", fps, "--bias-seconds", "1", "--trigger-seconds", "0.5", *extra]
    assert main([*args, "-o", str(out)]) == 0
    base, found = packets(out)
    rate, ticks = Fraction(fps), 1 / base
    assert ticks.denominator == 1
    starts = [frame_tick(n, rate, int(ticks)) for n in range(len(found))]
    assert [pts for pts, _ in found] == starts
    if not name.endswith(".mkv"):  # Matroska keeps one default duration, not one a frame
        assert {duration for _, duration in found} == {frame_tick(1, rate, int(ticks))}
    assert len(found) == math.floor(Fraction(3, 2) * rate + Fraction(1, 2))  # 1.5 s of frames
