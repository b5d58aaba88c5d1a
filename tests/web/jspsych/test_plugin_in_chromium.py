"""The jsPsych plugin in Chromium, in a study folder `afterimage-video jspsych` wrote: the
stills' own pixels on screen at device pixel ratios 1, 2 and 1.5, every onset on its planned
display frame, the data every trial saves; from disk and from a static server, with no
request outside the folder; and a display that cannot show 1:1 refused, then fixed."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from jspsych_helpers import (
    PLUGIN_ROOT,
    answer,
    on_planned_frames,
    plugin_rows,
    served,
    space,
    wait_image,
)
from pages_helpers import OpenPage, canvas_pixels
from PIL import Image
from playwright.sync_api import Page

from afterimage_video.cli.main import main
from afterimage_video.output.timing.timeline import frame_at

pytestmark = pytest.mark.slow

WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]
# Long enough for a screenshot of each image at a ratio of 2 on a busy machine; the
# frames are counted all the same.
SECONDS = ["--bias-seconds", "1.2", "--trigger-seconds", "1", "--refresh-samples", "10"]


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("study") / "hello"
    assert main(["jspsych", *WORD, *SECONDS, "-o", str(folder)]) == 0
    return folder


@pytest.fixture(scope="module")
def stills(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    folder = tmp_path_factory.mktemp("stills")
    assert main(["render", *WORD, "--stills", str(folder)]) == 0
    return {
        name: np.asarray(Image.open(folder / f"{name}.png").convert("RGB"))
        for name in ("bias", "trigger-1")
    }


def start(page: Page) -> None:
    """Past the full-screen request and the instructions, both with Space."""
    space(page, "#jspsych-fullscreen-btn")
    space(page, "#jspsych-survey-html-form")


def shown_then_answered(page: Page) -> dict[str, np.ndarray]:
    shown = {}
    for image in ("bias", "trigger-1"):
        wait_image(page, image)
        shown[image] = canvas_pixels(page)
    answer(page, "hello")
    return shown


def check_trial(row: dict, dpr: float, viewport: tuple[int, int]) -> None:
    assert row["dpr"] == dpr
    assert row["window"] == [round(viewport[0] * dpr), round(viewport[1] * dpr)]
    assert row["one_to_one"] is True and row["fit_problems"] == []
    assert row["refused"] is False and row["repeat"] is False
    assert row["response"] == "hello" and row["rt"] > 0
    assert isinstance(row["fullscreen"], bool)
    assert row["order"] == "afterimage"
    manifest = row["manifest"]
    assert (manifest["rules"]["name"], manifest["seed"], manifest["target"]) == ("f6", 1, "hello")
    assert manifest["size"] == [800, 600] and manifest["targets"] == ["text 'hello'"]
    refresh = row["refresh"]
    assert 4 < refresh["period_ms"] < 40 and refresh["samples"] == 10
    assert refresh["rate_hz"] == pytest.approx(1000 / refresh["period_ms"])
    onsets = row["onsets"]
    assert [o["image"] for o in onsets] == ["bias", "trigger-1"]
    # The plan: the trigger on frame round(1.2 s / period), halves up, as the videos cut.
    fps = 1000 / Fraction(repr(refresh["period_ms"]))
    assert [o["planned_frame"] for o in onsets] == [0, frame_at(Fraction("1.2"), fps)]
    assert on_planned_frames(onsets), onsets
    assert row["missed_frames"] == sum(o["missed"] for o in onsets if not o["skipped"])
    assert onsets[0]["onset_ms"] == 0
    if onsets[0]["missed"] == 0:  # the trigger's onset time agrees with its frame
        late = onsets[1]["onset_ms"] / refresh["period_ms"] - onsets[1]["planned_frame"]
        assert abs(late) < 1


@pytest.mark.parametrize(("dpr", "how"), [(1, "file"), (2, "server"), (1.5, "file")])
def test_the_stills_pixels_on_their_planned_frames(
    open_page: OpenPage,
    study: Path,
    stills: dict[str, np.ndarray],
    dpr: float,
    how: str,
) -> None:
    """A ratio of 1.5 is what a page zoom of 150 % gives: the canvas still lands on whole
    device pixels. A static server (here Python's) serves the folder as JATOS or Pavlovia
    would: nothing is fetched from outside it."""
    viewport = (1000, 760)
    if how == "server":
        with served(study) as url:
            page = open_page(study / "index.html", dpr=dpr, size=viewport)
            page.goto(url + "index.html")
            start(page)
            shown = shown_then_answered(page)
            base = url
    else:
        page = open_page(study / "index.html", dpr=dpr, size=viewport)
        start(page)
        shown = shown_then_answered(page)
        base = study.as_uri() + "/"
    for image, pixels in shown.items():
        assert pixels.shape == stills[image].shape  # 800 x 600 device pixels, whatever the ratio
        assert np.array_equal(pixels, stills[image]), image  # nothing scaled or smoothed
    assert page.evaluate("typeof window.jsPsych.run === 'function'")  # kept for scripts
    [row] = plugin_rows(page)
    check_trial(row, dpr, viewport)
    assert row["stimulus"] == "stimulus"
    page.wait_for_selector("text=The study is complete", timeout=10000)
    fetched = [u for u in page.requests_made if not u.startswith(("data:", study.as_uri()))]
    assert all(u.startswith(base) for u in fetched), fetched
    assert page.errors == []


def test_a_display_that_cannot_show_1_to_1_is_said_then_waited_for(
    open_page: OpenPage, tmp_path: Path
) -> None:
    """A window smaller than the image: the trial lists why and waits; enlarged, it goes
    on by itself. Shrunk again, the next trial waits too, and Space goes on without it."""
    folder = tmp_path / "two"
    # A bias long enough to shrink the window while it is up, on a busy machine too.
    short = ["--bias-seconds", "1", "--trigger-seconds", "0.1", "--refresh-samples", "10"]
    presets = ["experiment-red-f3", "experiment-low-f6"]
    assert main(["jspsych", *presets, *short, "-o", str(folder)]) == 0
    page = open_page(folder / "index.html", size=(640, 480))
    start(page)
    page.wait_for_selector(f"{PLUGIN_ROOT}[data-state='not-one-to-one']", state="attached")
    said = page.inner_text(PLUGIN_ROOT)
    assert "640 x 480 device pixels, smaller than the image (800 x 600)" in said
    page.set_viewport_size({"width": 1000, "height": 760})
    wait_image(page, "bias")
    page.set_viewport_size({"width": 640, "height": 480})  # during the showing
    answer(page, "red")
    page.wait_for_selector(f"{PLUGIN_ROOT}[data-state='not-one-to-one']", state="attached")
    space(page, f"{PLUGIN_ROOT} button")
    fixed, refused = plugin_rows(page)
    assert (fixed["stimulus"], refused["stimulus"]) == tuple(presets)
    assert fixed["refused"] is False and fixed["window"] == [1000, 760]
    # Made small during the showing: not 1:1 throughout, and the data says why.
    assert fixed["one_to_one"] is False and "smaller than the image" in fixed["fit_problems"][0]
    assert refused["refused"] is True and refused["one_to_one"] is False
    assert refused["onsets"] == [] and refused["response"] is None
    assert "smaller than the image" in refused["fit_problems"][0]
    assert page.errors == []
