"""Colour renders in every output keep their colours: each file decoded by Debian's ffmpeg and
its cell centres compared with the stills, channel by channel."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clirun import run_main
from PIL import Image
from probe import decoded_frames, rgb_from_ycbcr
from videotools import away_from_crosshair, cell_centres

from afterimage_video.grid import Geometry

WIDTH, HEIGHT = 400, 300
COLOUR = ["--text", "hi", "--text-colour", "cyan", "--background-colour", "white"]
SHORT = ["--size", f"{WIDTH}x{HEIGHT}", "--fps", "10", "--bias-seconds", "0.2"]
SHORT += ["--trigger-seconds", "0.2", "--seed", "3"]


def render_to(folder: Path, name: str, capsys: pytest.CaptureFixture[str], *extra: str) -> Path:
    output = folder / name
    status, _, err = run_main(
        ["render", *COLOUR, *SHORT, *extra, "--stills", folder / "stills", "-o", output], capsys
    )
    assert status == 0, err
    return output


def stills(folder: Path) -> tuple[Any, Any]:
    bias = np.asarray(Image.open(folder / "stills" / "bias.png").convert("RGB"), dtype=np.float64)
    trigger = np.asarray(
        Image.open(folder / "stills" / "trigger-1.png").convert("RGB"), dtype=np.float64
    )
    return bias, trigger


def centres(geometry: Geometry) -> tuple[Any, Any]:
    rows, columns = cell_centres(geometry)
    rows, columns = away_from_crosshair(geometry, rows, columns)
    return np.ix_(rows, columns)


def first_and_last(frames: np.ndarray[Any, Any]) -> tuple[Any, Any]:
    return frames[0], frames[-1]  # the bias's first frame, the trigger's last


def check(decoded: np.ndarray[Any, Any], folder: Path, square: int, most: float) -> None:
    bias, trigger = stills(folder)
    where = centres(Geometry(WIDTH, HEIGHT, square))
    first, last = first_and_last(decoded)
    for shown, still in ((first, bias), (last, trigger)):
        difference = np.abs(shown[where] - still[where])
        assert difference.max() <= most
        # The stills are colours: their channels differ at the centres.
        assert np.any(still[where][..., 0] != still[where][..., 1])


def rgb_frames(path: Path) -> np.ndarray[Any, Any]:
    raw = decoded_frames(path, "rgb24")
    return np.frombuffer(raw, np.uint8).reshape(-1, HEIGHT, WIDTH, 3).astype(np.float64)


def ycbcr_frames(
    path: Path, pix_fmt: str, bits: int, across: int, down: int
) -> np.ndarray[Any, Any]:
    raw = decoded_frames(path, pix_fmt)
    samples = 2 if bits > 8 else 1
    size = WIDTH * HEIGHT * samples
    frame = size + 2 * (WIDTH // across) * (HEIGHT // down) * samples
    return np.array(
        [
            rgb_from_ycbcr(raw[i : i + frame], WIDTH, HEIGHT, bits, across, down)
            for i in range(0, len(raw), frame)
        ]
    )


@pytest.mark.slow
def test_the_browser_mp4_keeps_cell_centre_colours_within_3_in_every_channel(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = render_to(tmp_path, "c.mp4", capsys)
    check(ycbcr_frames(path, "yuv420p", 8, 2, 2), tmp_path, 25, 3.0)
    document = json.loads(path.with_suffix(".json").read_text())
    assert document["colour"]["channels"] == "rgb"
    assert [c["seed"] for c in document["rules"]["channels"]] == [[3, 1], [3, 2], [3, 3]]


@pytest.mark.slow
def test_browser_444_keeps_colours_where_4_2_0_cannot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    small = ["--square", "13", "--blur", "13"]
    status, _, err = run_main(["render", *COLOUR, *SHORT, *small, "-o", tmp_path / "x.mp4"], capsys)
    assert status == 2 and "--profile browser-444" in err.splitlines()[-1]
    path = render_to(tmp_path, "c.mp4", capsys, *small, "--profile", "browser-444")
    check(ycbcr_frames(path, "yuv444p", 8, 1, 1), tmp_path, 13, 3.0)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "extra", "most"),
    [
        ("exact.mp4", ("--profile", "exact"), 0.0),
        ("archive.mkv", (), 0.0),
        ("frames/f-%04d.png", (), 0.0),
        ("c.gif", (), 0.0),
    ],
)
def test_the_exact_outputs_keep_every_cell_centre_exactly(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    name: str,
    extra: tuple[str, ...],
    most: float,
) -> None:
    path = render_to(tmp_path, name, capsys, *extra)
    if "%" in name:
        files = sorted(path.parent.glob("f-*.png"))
        decoded = np.array([np.asarray(Image.open(f).convert("RGB")) for f in files], np.float64)
    else:
        decoded = rgb_frames(path)
    check(decoded, tmp_path, 25, most)


@pytest.mark.slow
def test_prores_4444_keeps_colours_within_a_level(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = render_to(tmp_path, "c.mov", capsys, "--profile", "prores-4444")
    check(ycbcr_frames(path, "yuv444p12le", 12, 1, 1), tmp_path, 25, 1.0)


def test_a_colour_gif_reports_its_palette_merges(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    output = tmp_path / "c.gif"
    status, _, err = run_main(["render", *COLOUR, *SHORT, "-o", output], capsys)
    assert status == 0
    assert "trigger-1: a GIF frame holds at most 256 colours; merged" in err
    merges = json.loads(output.with_suffix(".json").read_text())["palette_merges"]["trigger-1"]
    assert merges["merged_count"] > 256 and len(merges["merged"]) == 64
    assert 0 < merges["largest_change"] < 64


@pytest.mark.slow
def test_the_colour_preview_video_shows_each_frame_as_seen_in_colour(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    seen = tmp_path / "seen.mp4"
    extra = ["--preview", str(tmp_path / "previews"), "--preview-video", str(seen)]
    # The paper's 20 s of bias, for an afterimage to see (after 0.2 s it is next to none).
    video = render_to(tmp_path, "v.mp4", capsys, *extra, "--bias-seconds", "20", "--fps", "5")
    frames, shown = rgb_frames(seen), rgb_frames(video)
    assert len(frames) == len(shown) == 101  # 20 s of bias, 0.2 s of trigger, at 5 fps
    bias, _ = stills(tmp_path)
    preview = np.asarray(Image.open(tmp_path / "previews" / "preview-1.png").convert("RGB"))
    where = centres(Geometry(WIDTH, HEIGHT, 25))
    # The bias as shown; then, at the trigger's onset, the predicted afterimage (in colour),
    # which is neither the bias nor the trigger. The preview video is coded frame by frame
    # at the browser profile's crf, with no check of the centres of its own: 6/255.
    assert np.abs(frames[0][where] - bias[where]).max() <= 6
    assert np.abs(frames[100][where] - preview[where].astype(np.float64)).max() <= 6
    assert np.any(preview[where][..., 0] != preview[where][..., 2])
    assert np.abs(frames[100][where] - shown[100][where]).max() > 10
