"""Exhibition loops: a card before every play, a rest after every play, plays to a duration."""

from __future__ import annotations

import json
import os
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from probe import counted_frames, decoded_frames

from afterimage_video.output.container.quicktime import atom_paths
from afterimage_video.output.pictures.exhibition import mean_grey, parse_duration
from afterimage_video.output.timing.timeline import Timing, plan

BASE = ["render", "--text", "hi", "--size", "320x240", "--square", "20", "--blur", "13"]
BASE += ["--fps", "10", "--bias-seconds", "2", "--trigger-seconds", "1"]


def test_every_play_gets_its_card_before_and_its_rest_after_the_last_included() -> None:
    timing = Timing(
        fps=Fraction(10),
        bias_seconds=Fraction(2),
        trigger_seconds=(Fraction(1),),
        card_seconds=Fraction(1, 2),
        rest_seconds=Fraction(3),
        duration=Fraction(20),
    )
    planned = plan(timing, 1)
    assert planned.plays == 4  # plays of 6.5 s until 20 s is reached: 26 s
    kinds = [segment.kind for segment in planned.timeline.segments]
    assert kinds == ["card", "bias", "trigger", "rest"] * 4
    assert planned.timeline.frame_count == 260
    assert planned.timeline.segments[-1].frame_count == 30  # the last rest is kept


@pytest.mark.parametrize(
    ("text", "seconds"), [("1h", 3600), ("90min", 5400), ("45s", 45), ("600", 600), ("1.5h", 5400)]
)
def test_durations_take_seconds_minutes_and_hours(text: str, seconds: int) -> None:
    assert parse_duration(text) == seconds


@pytest.mark.slow
def test_a_loop_with_rests_and_cards_decodes_as_its_manifest_says(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "room.mp4"
    stills = tmp_path / "stills"
    args = [*BASE, "--rest-seconds", "1", "--card-seconds", "0.5", "--duration", "9s"]
    status, _, err = run_cli(*args, "--stills", stills, "-o", out)
    assert status == 0, err
    manifest = json.loads((tmp_path / "room.json").read_text())
    segments = manifest["segments"]
    assert [s["kind"] for s in segments] == ["card", "bias", "trigger", "rest"] * 2
    assert manifest["plays"] == 2 and manifest["frame_count"] == counted_frames(out) == 90
    frames = np.frombuffer(decoded_frames(out, "rgb24"), np.uint8).reshape(-1, 240, 320, 3)
    trigger = np.asarray(Image.open(stills / "trigger-1.png").convert("RGB"))
    rest = frames[segments[3]["first_frame"]]
    corner = rest[:60, :60].astype(int)  # far from the crosshair: the uniform grey
    assert np.abs(corner - mean_grey(trigger)).max() <= 2
    assert not any(b"elst" in path for path in atom_paths(out)), "loops seamlessly"


def test_the_rest_level_and_a_card_picture_are_used(tmp_path: Path, run_cli) -> None:  # type: ignore[no-untyped-def]
    picture = tmp_path / "card.png"
    Image.new("RGB", (40, 20), (250, 10, 10)).save(picture)
    out = tmp_path / "room.mkv"
    args = [*BASE, "--rest-seconds", "0.5", "--rest-level", "0.5", "--card", picture]
    status, _, err = run_cli(*args, "-o", out)
    assert status == 0, err
    manifest = json.loads((tmp_path / "room.json").read_text())
    card, _, _, rest = manifest["segments"]
    frames = np.frombuffer(decoded_frames(out, "rgb24"), np.uint8).reshape(-1, 240, 320, 3)
    assert (frames[rest["first_frame"]][0, 0] == 128).all()  # 0.5 x 255, rounded half up
    middle = frames[card["first_frame"]][120, 100]
    assert tuple(middle) == (250, 10, 10)  # the picture, scaled to fit, in the middle
    assert card["frame_count"] == 50  # 5 s by default


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        (["--duration", "1h", "--loop", "2"], "give one"),
        (["--rest-level", "2", "--rest-seconds", "1"], "outside 0..1"),
        (["--duration", "soon"], "e.g. 1h"),
        (["--duration", "25h"], "at most 24 h"),
        (["--card", "missing.png"], "missing.png: card picture file not found"),
    ],
)
def test_bad_loop_options_are_refused_and_nothing_is_written(
    tmp_path: Path, run_cli, extra: list[str], words: str
) -> None:  # type: ignore[no-untyped-def]
    extra = [str(tmp_path / e) if e.endswith(".png") else e for e in extra]
    status, _, err = run_cli(*BASE, *extra, "-o", tmp_path / "x.mp4")
    assert status == 2
    assert words in err.strip().splitlines()[-1]
    assert os.listdir(tmp_path) == []
