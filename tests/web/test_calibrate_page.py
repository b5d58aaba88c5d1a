"""The calibration page in chromium: geometry, gamma and the tuning procedure end to end."""

from __future__ import annotations

import json
import math
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from pagedata import page_data, with_data
from pages_helpers import OpenPage, wait_state
from playwright.sync_api import Page

from afterimage_video.perception.construct import read_calibration
from afterimage_video.rendering.display import load_display
from afterimage_video.rendering.viewing import Viewing, display_geometry
from afterimage_video.rules.ruleset import load_rule_set_file
from afterimage_video.rules.tuning import construction
from afterimage_video.web.calibration import CalibrationRequest, CalibrationTiming, calibration_page

pytestmark = pytest.mark.slow

QUICK = CalibrationTiming(Fraction(1, 30), Fraction(1, 30), Fraction(1, 60))


def write_page(folder: Path, rules: str, viewing: Viewing | None = None) -> Path:
    viewing = viewing or Viewing(Fraction(98), Fraction(60))
    request = CalibrationRequest(
        construction=construction(rules),
        geometry=display_geometry(viewing),
        viewing=viewing,
        timing=QUICK,
    )
    path = folder / f"calibrate-{rules}.html"
    path.write_text(calibration_page(request), encoding="utf-8")
    return path


def started(open_page: OpenPage, path: Path, dpr: float = 1) -> Page:
    page = open_page(path, dpr)
    wait_state(page, "intro")
    assert page.errors == []  # type: ignore[attr-defined]
    return page


def through_setup(page: Page, card_css: float | None = None) -> None:
    """Intro, card, distance (typed) and gamma, each left by Space or its button."""
    page.keyboard.press("Space")
    wait_state(page, "card")
    if card_css is not None:
        page.fill("#card-width", str(card_css))
    page.click("#continue-card")
    wait_state(page, "distance")
    page.fill("#distance", "55")
    page.click("#continue-distance")
    wait_state(page, "gamma")
    page.keyboard.press("ArrowRight")  # 2.2 -> 2.4
    page.keyboard.press("Space")
    wait_state(page, "tune")


def observe(page: Page, hidden: dict[int, float], half_width: float = 0.01) -> list[dict[str, Any]]:
    """A scripted observer: at each question, the tuned pair's t against a hidden even point
    (by level), lighter above it, darker below, even within half_width."""
    trials = []
    while True:
        page.wait_for_function(
            "['tune', 'done'].includes(afterimage.state)"
            " || (afterimage.state === 'question' && afterimage.trial !== null)",
            timeout=60000,
        )
        state = page.evaluate("window.afterimage.state")
        if state == "done":
            return trials
        if state == "tune":
            page.keyboard.press("Space")
            page.wait_for_function("window.afterimage.state !== 'tune'", timeout=60000)
            continue
        trial = page.evaluate("window.afterimage.trial")
        point = hidden[trial["level"]]
        key = (
            "L"
            if trial["t"] > point + half_width
            else "D"
            if trial["t"] < point - half_width
            else "E"
        )
        trials.append({**trial, "key": key})
        if len(trials) % 2:  # every other answer by its button, the rest by its key
            page.click({"L": "#lighter", "D": "#darker", "E": "#even"}[key])
        else:
            page.keyboard.press(key)
        # The answer is in the log at once; waiting for the state to leave "question" could
        # miss a short trial's "playing" on a loaded machine.
        page.wait_for_function(f"window.afterimage.log.length >= {len(trials)}", timeout=60000)


def test_a_scripted_observer_gets_its_hidden_even_points_back(
    open_page: OpenPage, tmp_path: Path
) -> None:
    page = started(open_page, write_page(tmp_path, "f6"))
    through_setup(page, card_css=700)  # 700 CSS px at dpr 1: 208 dpi, twice the trials' 98
    # f6: t1 in (0, t1) -> a1 and t4 in (1, t4) -> a2; this display's even points.
    hidden = {1: 0.31, 2: 0.69}
    trials = observe(page, hidden)
    found = page.evaluate("window.afterimage.results()")
    by_level = {level: [t for t in trials if t["level"] == level] for level in (1, 2)}
    assert all(1 <= len(found_trials) <= 8 for found_trials in by_level.values())
    assert by_level[1][0]["t"] == 0.25 and by_level[2][0]["t"] == 0.74  # from the prediction
    assert by_level[1][0]["bias"] == 0 and by_level[2][0]["bias"] == 1
    pairs = found["rules"]["pairs"]
    assert pairs[1][1] == pytest.approx(0.31, abs=0.03)
    assert pairs[3][1] == pytest.approx(0.69, abs=0.03)
    assert [pair[2] for pair in pairs] == [1, 1, 2, 2]
    assert (pairs[0][:2], pairs[2][:2]) == ([1, 0.52], [0, 0.48])
    display = found["display"]
    assert display["distance_cm"] == 55 and display["gamma"] == 2.4
    assert display["dpi"] == pytest.approx(700 / (85.6 / 25.4), abs=0.1)
    # The trials were drawn for 98@60: the last screen says how to draw them for this one.
    note = page.text_content("#done-geometry") or ""
    assert "--viewing 208@55" in note and "drawn for 98@60" in note
    # 800 x 600 px in a 1000 x 760 window at dpr 1: every trial was drawn 1:1.
    assert all(trial["one_to_one"] for trial in found["trials"])
    assert page.text_content("#status") == ""
    stored = json.loads(page.evaluate("localStorage.getItem('afterimage-calibration')"))
    assert stored["rules"]["pairs"] == pairs


def test_the_downloads_load_as_a_display_profile_and_a_rule_set(
    open_page: OpenPage, tmp_path: Path
) -> None:
    page = started(open_page, write_page(tmp_path, "f2"))
    through_setup(page)
    observe(page, {2: 0.84, 1: 0.2})
    page.fill("#display-name", "test-screen")
    saved = {}
    for button in ("download-display", "download-rules", "download-results"):
        with page.expect_download() as download:
            page.click(f"#{button}")
        target = tmp_path / download.value.suggested_filename
        download.value.save_as(target)
        saved[button] = target
    assert saved["download-display"].name == "test-screen.toml"
    profile = load_display(saved["download-display"])
    rules = load_rule_set_file(saved["download-rules"])
    assert rules.name == "f2-test-screen"
    assert profile.tuned("f2") == rules
    assert rules.pairs[2].trigger == pytest.approx(0.84, abs=0.03)
    assert rules.pairs[3].trigger == pytest.approx(0.2, abs=0.03)
    assert profile.viewing.distance_cm == 55
    answers = json.loads(saved["download-results"].read_text())
    assert {t["answer"] for t in answers["trials"]} <= {"lighter", "darker", "even"}
    # ... and the answers file is what model fit reads.
    calibration = read_calibration(saved["download-results"])
    assert calibration.tunes == "f2" and calibration.tuned == rules


@pytest.mark.parametrize("scale", [1, 2])
def test_the_card_step_gives_the_dpi_within_2_percent(
    open_page: OpenPage, tmp_path: Path, scale: float
) -> None:
    # A screen of 141 device pixels per inch: the card there is 85.6 / 25.4 x 141 device
    # px wide. The viewer widens the rectangle with the arrow keys until it measures so.
    dpi = 141
    page = started(open_page, write_page(tmp_path, "f3"), scale)
    page.keyboard.press("Space")
    wait_state(page, "card")
    wanted = 85.6 / 25.4 * dpi / scale
    for _ in range(500):
        width = page.evaluate("document.getElementById('card').getBoundingClientRect().width")
        if abs(width - wanted) < 1:
            break
        step = "Shift+ArrowRight" if wanted - width > 10 else "ArrowRight"
        if width > wanted:
            step = "Shift+ArrowLeft" if width - wanted > 10 else "ArrowLeft"
        page.keyboard.press(step)
    page.keyboard.press("Space")
    wait_state(page, "distance")
    found = page.evaluate("window.afterimage.results().display.dpi")
    assert found == pytest.approx(dpi, rel=0.02)


def test_the_blind_spot_gives_the_distance_from_where_the_dot_vanished(
    open_page: OpenPage, tmp_path: Path
) -> None:
    page = started(open_page, write_page(tmp_path, "f2"))
    page.keyboard.press("Space")
    wait_state(page, "card")
    page.fill("#card-width", "400")  # 400 CSS px at dpr 1: 118.7 dpi
    page.click("#continue-card")
    wait_state(page, "distance")
    page.click("#blind-spot")
    page.wait_for_timeout(1500)  # the dot moves 2 cm a second
    page.keyboard.press("Space")
    found = page.evaluate("window.afterimage.blindSpot")
    dpi = 400 / (85.6 / 25.4)
    offset_cm = found["offset_px"] / dpi * 2.54
    assert 2 < offset_cm < 6  # about 1.5 s at 2 cm/s, give or take the page's start
    assert found["distance_cm"] == round(offset_cm / math.tan(math.radians(13.5)))
    assert page.input_value("#distance") == str(found["distance_cm"])
    page.keyboard.press("Space")
    wait_state(page, "gamma")
    assert page.evaluate("window.afterimage.results().display.distance_cm") == found["distance_cm"]


def test_a_window_too_small_for_1_to_1_is_said_and_logged(
    open_page: OpenPage, tmp_path: Path
) -> None:
    page = open_page(write_page(tmp_path, "f3"), 1, (700, 500))  # smaller than 800 x 600
    wait_state(page, "intro")
    through_setup(page)
    page.keyboard.press("Space")
    page.wait_for_function("afterimage.state === 'question'", timeout=60000)
    assert "Not shown 1:1: the window is 700 x 500 device pixels" in page.text_content("#status")
    page.keyboard.press("E")
    page.wait_for_function("afterimage.log.length === 1", timeout=60000)
    assert page.evaluate("afterimage.log[0].one_to_one") is False


def test_trial_images_that_cannot_be_read_are_said_and_the_setup_is_kept(
    open_page: OpenPage, tmp_path: Path
) -> None:
    path = write_page(tmp_path, "f3")
    html = path.read_text(encoding="utf-8")
    data = page_data(html)
    data["parameters"][0]["maps"]["bias"] = "not base64!"
    path.write_text(with_data(html, data), encoding="utf-8")
    page = started(open_page, path)
    page.keyboard.press("Space")
    page.click("#continue-card")
    page.fill("#distance", "55")
    page.click("#continue-distance")
    wait_state(page, "gamma")
    page.keyboard.press("Space")  # the first parameter's trial images are read now
    wait_state(page, "failed")
    status = page.inner_text("#status")
    name = data["parameters"][0]["name"]
    expected = f"The calibration cannot go on: the trial images of {name} cannot be read"
    assert status.startswith(expected), status
    assert page.is_visible("#status")
    kept = json.loads(page.evaluate("localStorage.getItem('afterimage-calibration')"))
    assert kept["display"]["distance_cm"] == 55
    assert page.errors == []


def test_channels_tune_each_primary_and_give_a_rule_set_each(
    open_page: OpenPage, tmp_path: Path
) -> None:
    viewing = Viewing(Fraction(98), Fraction(60))
    request = CalibrationRequest(
        construction=construction("f6"),
        geometry=display_geometry(viewing),
        viewing=viewing,
        timing=QUICK,
        channels=("red", "green", "blue"),
    )
    path = tmp_path / "calibrate-rgb.html"
    path.write_text(calibration_page(request), encoding="utf-8")
    data = page_data(path)
    assert [p["channel"] for p in data["parameters"]] == [0, 0, 1, 1, 2, 2]
    assert data["channels"] == {"names": ["red", "green", "blue"], "others": 128}
    page = started(open_page, path)
    through_setup(page)
    # Each primary's own even points: red's a1 at 0.29, green's at 0.25, blue's at 0.21.
    hidden = {"red": 0.29, "green": 0.25, "blue": 0.21}
    trials = []
    while True:
        page.wait_for_function(
            "['tune', 'done'].includes(afterimage.state)"
            " || (afterimage.state === 'question' && afterimage.trial !== null)",
            timeout=60000,
        )
        state = page.evaluate("window.afterimage.state")
        if state == "done":
            break
        if state == "tune":
            page.keyboard.press("Space")
            page.wait_for_function("window.afterimage.state !== 'tune'", timeout=60000)
            continue
        trial = page.evaluate("window.afterimage.trial")
        name = trial["parameter"].rsplit("(", 1)[1].rstrip(")")
        point = hidden[name] if trial["level"] == 1 else 0.74
        key = "L" if trial["t"] > point + 0.02 else "D" if trial["t"] < point - 0.02 else "E"
        trials.append(trial)
        page.keyboard.press(key)
        page.wait_for_function(f"window.afterimage.log.length >= {len(trials)}", timeout=60000)
    found = page.evaluate("window.afterimage.results()")
    names = [rules["name"] for rules in found["channel_rules"]]
    assert names == ["f6-red-my-display", "f6-green-my-display", "f6-blue-my-display"]
    for rules, name in zip(found["channel_rules"], ("red", "green", "blue"), strict=True):
        assert rules["pairs"][1][1] == pytest.approx(hidden[name], abs=0.03)
    shown = page.text_content("#done-rules") or ""
    assert shown.count("pairs = ") == 3
    # The profile holds each primary's own tuning, which render --display uses per channel,
    # and no grey tuning (the greys were not tuned).
    profile_path = tmp_path / "my-display.toml"
    profile_path.write_text(page.text_content("#done-display") or "", encoding="utf-8")
    profile = load_display(profile_path)
    assert profile.rules == {} and list(profile.primaries) == ["red", "green", "blue"]
    for rules, name in zip(found["channel_rules"], ("red", "green", "blue"), strict=True):
        tuned = profile.tuned_on(name, "f6")
        assert tuned is not None and tuned.name == rules["name"]
        assert tuned.as_triples() == [list(pair) for pair in rules["pairs"]]
