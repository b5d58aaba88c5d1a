"""The player page in Chromium: onsets on their planned display frames, the stills' own
pixels on screen at device pixel ratios 1 and 2, the keys, the log and its download."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from pagedata import page_data, with_data
from pages_helpers import OpenPage, canvas_pixels, wait_onset, wait_state
from PIL import Image

from afterimage_video.cli.main import main
from afterimage_video.grid import Geometry
from afterimage_video.output.export.export import cell_centre_mask
from afterimage_video.output.timing.timeline import frame_at

pytestmark = pytest.mark.slow

WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]


def write_player(path: Path, *args: str) -> Path:
    assert main(["player", *WORD, *args, "-o", str(path)]) == 0
    return path


@pytest.fixture(scope="module")
def stills(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    folder = tmp_path_factory.mktemp("stills")
    assert main(["render", *WORD, "--stills", str(folder)]) == 0
    return {
        name: np.asarray(Image.open(folder / f"{name}.png").convert("RGB"))
        for name in ("bias", "trigger-1")
    }


@pytest.fixture(scope="module")
def short_player(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Three plays of a 0.1 s card, 0.3 s bias, 0.2 s trigger and 0.15 s rest: twelve
    onsets, a few frames each."""
    folder = tmp_path_factory.mktemp("player")
    args = ["--bias-seconds", "0.3", "--trigger-seconds", "0.2", "--loop", "3"]
    args += ["--card", "Fixate", "--card-seconds", "0.1", "--rest-seconds", "0.15"]
    return write_player(folder / "short.html", *args)


def planned_first_frames(seconds: list[float], period_ms: float) -> list[int]:
    """Segment k starts on frame round(cumulative seconds / period), halves up, exactly: the
    video timeline's rule, the seconds and the measured period taken as the decimals that
    the page's JSON and JavaScript write them as (the shortest that give the number)."""
    fps = 1000 / Fraction(repr(period_ms))
    starts, elapsed = [], Fraction(0)
    for duration in seconds:
        starts.append(frame_at(elapsed, fps))
        elapsed += Fraction(repr(duration))
    return starts


@pytest.mark.parametrize("dpr", [1, 2])
def test_every_onset_within_a_frame_of_its_plan(
    open_page: OpenPage, short_player: Path, dpr: int
) -> None:
    page = open_page(short_player, dpr=dpr)
    wait_state(page, "ready")
    page.keyboard.press("Space")
    wait_state(page, "done")
    api = page.evaluate(
        "({log: afterimage.log, plan: afterimage.plan, refresh: afterimage.refresh})"
    )
    period = api["refresh"]["period_ms"]
    assert 4 < period < 40  # a display's refresh: 25..240 Hz
    seconds = [0.1, 0.3, 0.2, 0.15] * 3
    assert [s["seconds"] for s in api["plan"]] == pytest.approx(seconds)
    planned = planned_first_frames(seconds, period)
    assert [s["first_frame"] for s in api["plan"]] == planned
    log = api["log"]
    assert [entry["image"] for entry in log] == ["card", "bias", "trigger-1", "rest"] * 3
    assert [entry["planned_frame"] for entry in log] == planned
    start = log[0]["onset_ms"]
    for before, entry in zip([None, *log], log, strict=False):
        # A frame the browser missed is in the log; only then may an onset come late.
        excused = before is not None and before["missed"] > 0
        assert entry["frame"] == entry["planned_frame"] or excused, entry
        assert not entry["skipped"] or excused, entry
        if not entry["skipped"]:
            on_screen_frames = (entry["onset_ms"] - start) / period
            assert abs(on_screen_frames - entry["planned_frame"]) <= 1 or excused, entry
    assert page.errors == []


@pytest.mark.parametrize(
    ("dpr", "order"),
    [(1, "afterimage"), (1, "normal"), (2, "afterimage"), (2, "normal"), (1.5, "afterimage")],
)
def test_screen_shows_the_stills_pixels(
    open_page: OpenPage, tmp_path: Path, stills: dict[str, np.ndarray], dpr: float, order: str
) -> None:
    """Afterimage order shows the bias first, normal order the trigger: each held long
    enough for a screenshot, then stopped with Esc. A ratio of 1.5 is what a page zoom of
    150 % gives: the canvas still lands on whole device pixels, and the page says 1:1."""
    page_path = write_player(
        tmp_path / "p.html", "--bias-seconds", "30", "--trigger-seconds", "30", "--order", order
    )
    image = "bias" if order == "afterimage" else "trigger-1"
    page = open_page(page_path, dpr=dpr)
    wait_state(page, "ready")
    assert page.evaluate("afterimage.fit.one_to_one") is True
    page.keyboard.press("Space")
    wait_onset(page, image)
    shown = canvas_pixels(page)
    page.keyboard.press("Escape")
    wait_state(page, "stopped")
    still = stills[image]
    assert shown.shape == still.shape  # 800 x 600 device pixels, whatever the ratio
    centres = cell_centre_mask(Geometry())
    assert np.array_equal(shown[centres], still[centres])
    green = (still == [0, 255, 0]).all(axis=2)
    assert green.sum() >= 2 * 40 - 1  # two 40-px hairlines, crossing
    assert np.array_equal(shown[green], still[green])
    assert np.array_equal(shown, still)  # and every other pixel: nothing scaled or smoothed


def test_keys_stop_repeat_help_and_the_log_download(open_page: OpenPage, tmp_path: Path) -> None:
    page_path = write_player(
        tmp_path / "k.html", "--bias-seconds", "30", "--trigger-seconds", "0.1"
    )
    page = open_page(page_path)
    wait_state(page, "ready")
    assert page.is_hidden("#keys")
    page.keyboard.press("?")
    assert page.is_visible("#keys")
    page.keyboard.press("Space")
    wait_onset(page, "bias")
    assert page.evaluate("afterimage.state") == "playing"
    assert page.is_hidden("#intro")
    page.keyboard.press("Escape")
    wait_state(page, "stopped")
    page.keyboard.press("r")
    wait_state(page, "playing")
    page.keyboard.press("Escape")  # at once: even before the first frame, it stops
    wait_state(page, "stopped")
    with page.expect_download() as download_info:
        page.click("#download-log")
    download = download_info.value
    assert download.suggested_filename == "afterimage-log.json"
    document = json.loads(Path(download.path()).read_text())
    assert document["page"] == "player"
    assert [run["stopped"] for run in document["runs"]] == [True, True]
    assert document["runs"][0]["log"][0]["image"] == "bias"
    assert len(document["runs"][1]["log"]) <= 1
    assert document["refresh"]["period_ms"] > 0
    assert document["fit"]["one_to_one"] is True
    assert [s["image"] for s in document["segments"]] == ["bias", "trigger-1"]


def test_a_click_starts_and_nothing_is_fetched(open_page: OpenPage, short_player: Path) -> None:
    """Under the page's own Content-Security-Policy, which forbids every request."""
    page = open_page(short_player, csp=True)
    page.wait_for_selector("body[data-state=ready]", state="attached")
    page.mouse.click(5, 5)
    page.wait_for_selector("body[data-state=done]", state="attached")
    assert len(page.evaluate("afterimage.log")) == 12
    assert page.evaluate("afterimage.runs.length") == 1
    fetched = [url for url in page.requests_made if not url.startswith("data:")]
    assert fetched == [short_player.as_uri()]
    assert page.errors == []


def test_a_window_too_small_is_said_before_starting(
    open_page: OpenPage, short_player: Path
) -> None:
    page = open_page(short_player, dpr=1, size=(640, 480))
    wait_state(page, "ready")
    fit = page.evaluate("afterimage.fit")
    assert fit["one_to_one"] is False
    assert "640 x 480 device pixels, smaller than the image (800 x 600)" in fit["problems"][0]
    assert "smaller than the image" in page.inner_text("#problems")
    assert page.evaluate("afterimage.logDocument().fit.one_to_one") is False


# A PNG's signature and nothing after it: Chromium cannot decode it.
NO_PNG = "data:image/png;base64,iVBORw0KGgo="


def test_an_image_that_cannot_be_decoded_is_said_and_nothing_plays(
    open_page: OpenPage, short_player: Path, tmp_path: Path
) -> None:
    html = short_player.read_text(encoding="utf-8")
    data = page_data(html)
    data["images"]["trigger-1"] = NO_PNG
    broken = tmp_path / "broken.html"
    broken.write_text(with_data(html, data), encoding="utf-8")
    page = open_page(broken)
    wait_state(page, "failed")
    status = page.inner_text("#status")
    assert status.startswith("This page cannot play: the image trigger-1 cannot be decoded"), status
    assert page.is_visible("#status")
    page.keyboard.press("Space")
    page.mouse.click(5, 5)
    assert page.evaluate("[afterimage.state, afterimage.runs.length]") == ["failed", 0]
    assert page.errors == []
