"""The calibration's arithmetic (web/calibrate.js), run in chromium."""

from __future__ import annotations

import math
from importlib import resources
from typing import Any

import numpy as np
import pytest
from playwright.sync_api import Browser

from afterimage_video.rendering.images import box_blur, window_sums

pytestmark = pytest.mark.slow  # a browser start is over 2 s


def evaluate(browser: Browser, script: str, argument: Any = None) -> Any:
    """Run `script` (a function expression) on a blank page with calibrate.js loaded."""
    source = resources.files("afterimage_video.web").joinpath("calibrate.js").read_text("utf-8")
    page = browser.new_page()
    try:
        page.set_content("<!doctype html><title>calibrate.js</title>")
        page.add_script_tag(content=source)
        return page.evaluate(script, argument)
    finally:
        page.close()


# A scripted observer: lighter above the hidden point's even band, darker below.
RUN_ALL = """({cases, spec}) => cases.map(([hidden, start, halfWidth]) => {
  const C = window.AfterimageCalibrate;
  const observer = (t) => t > hidden + halfWidth ? "lighter"
    : t < hidden - halfWidth ? "darker" : "even";
  return C.runTuning({...spec, start}, observer);
})"""


def test_the_procedure_finds_a_hidden_even_point_within_003_in_8_trials(
    browser: Browser,
) -> None:
    # Hidden points over the range, the model's prediction up to 0.25 away, even bands
    # from a sharp point to 0.04 wide.
    cases = [
        [hidden, min(1.0, max(0.0, hidden + offset)), half]
        for hidden in np.arange(0.05, 0.96, 0.05)
        for offset in (-0.25, -0.1, -0.02, 0.0, 0.07, 0.25)
        for half in (0.0, 0.01, 0.02)
    ]
    runs = evaluate(browser, RUN_ALL, {"cases": cases, "spec": {}})
    for (hidden, start, half), run in zip(cases, runs, strict=True):
        assert len(run["history"]) <= 8
        assert run["history"][0]["value"] == pytest.approx(start, abs=1e-4)
        assert abs(run["value"] - hidden) <= 0.03, (hidden, start, half, run)
    # Bisection once bracketed: within 0.015 of the point whatever the start.
    errors = [abs(run["value"] - case[0]) for case, run in zip(cases, runs, strict=True)]
    assert max(errors) <= 0.015


def test_the_procedure_stops_early_once_the_bracket_is_narrow(browser: Browser) -> None:
    [run] = evaluate(browser, RUN_ALL, {"cases": [[0.87, 0.85, 0.0]], "spec": {}})
    values = [entry["value"] for entry in run["history"]]
    assert values[:2] == [0.85, 0.89]  # darker, then a step of 0.04 up: lighter
    assert len(values) < 8 and run["value"] == pytest.approx(0.87, abs=0.01)


def test_the_range_is_kept_and_its_end_ends_the_search(browser: Browser) -> None:
    spec = {"low": 0.0, "high": 0.5}
    [run] = evaluate(browser, RUN_ALL, {"cases": [[0.7, 0.45, 0.0]], "spec": spec})
    values = [entry["value"] for entry in run["history"]]
    assert values == [0.45, 0.49, 0.5]  # clamped to the range, then nothing further
    assert run["value"] == 0.5


def test_a_bad_answer_is_refused(browser: Browser) -> None:
    script = """() => { try { window.AfterimageCalibrate.nextValue({start: 0.5},
        [{value: 0.5, answer: "brighter"}]); return null } catch (e) { return e.message } }"""
    assert "one of lighter, darker, even" in evaluate(browser, script)


def test_card_blind_spot_and_gamma_arithmetic(browser: Browser) -> None:
    script = """() => { const C = window.AfterimageCalibrate; return {
      dpi: C.dpiFromCard(C.cardWidthCss(227, 2), 2), width96: C.cardWidthCss(96, 1),
      distance: C.distanceFromBlindSpot(98 * 11.5 / 2.54, 98),
      grey22: C.greyForGamma(2.2), gamma186: C.gammaFromGrey(186) } }"""
    found: dict[str, Any] = evaluate(browser, script)
    assert found["dpi"] == pytest.approx(227)
    assert found["width96"] == pytest.approx(85.6 / 25.4 * 96)  # 323.5 CSS px
    # A marker 11.5 cm from fixation vanishing at 13.5 degrees: 47.9 cm away.
    assert found["distance"] == pytest.approx(11.5 / math.tan(math.radians(13.5)))
    assert found["grey22"] == round(255 * 0.5 ** (1 / 2.2))  # 186
    assert (186 / 255) ** found["gamma186"] == pytest.approx(0.5)


def test_a_composed_trial_image_equals_the_packages_box_blur(browser: Browser) -> None:
    # Two greys in a random cell mask, blurred 13 x 13 by the package; the page's blend of
    # the window counts must give the same pixels.
    rng = np.random.default_rng(3)
    mask = np.kron(rng.integers(0, 2, (6, 8)), np.ones((25, 25), dtype=np.int64))
    other, tuned = 0.15, 0.87
    greys = np.where(mask == 1, int(tuned * 255 + 0.5), int(other * 255 + 0.5)).astype(np.uint8)
    expected = box_blur(greys, 13)
    counts = window_sums(mask, 13)
    script = """({counts, area, other, tuned}) => Array.from(
      window.AfterimageCalibrate.composeImage(counts, new Array(counts.length).fill(0), area,
        other, tuned, {edge: [0, 0, 0], hairline: [0, 255, 0]})).filter((_, i) => i % 4 === 0)"""
    argument = {"counts": counts.ravel().tolist(), "area": 169, "other": other, "tuned": tuned}
    found = np.array(evaluate(browser, script, argument), dtype=np.uint8).reshape(mask.shape)
    assert np.array_equal(found, expected)


def test_a_channel_trial_varies_one_primary_and_holds_the_others(browser: Browser) -> None:
    script = """() => Array.from(window.AfterimageCalibrate.composeImage([0, 169, 84], [0, 0, 2],
        169, 0.25, 0.74, {edge: [0, 0, 0], hairline: [0, 255, 0], channel: 1, others: 128}))"""
    pixels = np.array(evaluate(browser, script)).reshape(3, 4)
    other, tuned = 64, 189  # round(0.25 x 255), round(0.74 x 255)
    assert pixels[0].tolist() == [128, other, 128, 255]
    assert pixels[1].tolist() == [128, tuned, 128, 255]
    assert pixels[2].tolist() == [0, 255, 0, 255]  # the hairline is the crosshair's own
