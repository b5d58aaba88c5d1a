"""The plugin's parameters in Chromium, in a study folder whose timeline.js a researcher has
rewritten: keys from the first trigger's onset on (and after the showing, with the prompt),
normal order with two triggers and a duration each, require_one_to_one off, jsPsych's
visual simulation, and the end of a study on JATOS (a stand-in jatos.js)."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
from jspsych_helpers import (
    PLUGIN_ROOT,
    after_row,
    answer,
    on_planned_frames,
    plugin_rows,
    rows,
    space,
    wait_image,
)
from pages_helpers import OpenPage
from playwright.sync_api import Download, Page

from afterimage_video.cli.main import main
from afterimage_video.output.timing.timeline import frame_at

pytestmark = pytest.mark.slow

TWO = ["--text", "hello", "--text", "world", "--rules", "f6", "--seed", "1"]

PARAMETERS_TIMELINE = """
const jsPsych = initJsPsych();
window.jsPsych = jsPsych;
const s = afterimageStudy.stimuli.stimulus;
const base = { type: jsPsychAfterimage, bias: s.bias, triggers: s.triggers,
               surround: s.surround, refresh_samples: 10 };
jsPsych.run([
  { ...base, bias_seconds: 0.8, trigger_seconds: 0.3, response: "keys", choices: ["f"] },
  { ...base, order: "normal", bias_seconds: 0.2, trigger_seconds: [0.1, 0.2],
    response: "keys", choices: ["f"], prompt: "<p id='press'>Press F</p>" },
  { ...base, bias_seconds: 0.1, trigger_seconds: 0.1, require_one_to_one: false },
]).then(() => { window.finished = true; });
"""

SIMULATED_TIMELINE = """
const jsPsych = initJsPsych();
window.jsPsych = jsPsych;
const s = afterimageStudy.stimuli.stimulus;
const base = { type: jsPsychAfterimage, bias: s.bias, triggers: s.triggers,
               bias_seconds: 0.1, trigger_seconds: 0.1, refresh_samples: 10 };
jsPsych.simulate([
  { ...base, response: "text", question: "<p>What was it?</p>" },
  { ...base, response: "keys", choices: ["f", "j"] },
], "visual").then(() => { window.finished = true; });
"""


def study_with(tmp_path: Path, timeline: str) -> Path:
    folder = tmp_path / "study"
    assert main(["jspsych", *TWO, "-o", str(folder)]) == 0
    (folder / "timeline.js").write_text(timeline, encoding="utf-8")
    return folder


def planned(seconds: list[str], period_ms: float) -> list[int]:
    fps = 1000 / Fraction(repr(period_ms))
    starts, elapsed = [], Fraction(0)
    for duration in seconds:
        starts.append(frame_at(elapsed, fps))
        elapsed += Fraction(duration)
    return starts


def check_showing(row: dict[str, Any], images: list[str], seconds: list[str]) -> None:
    onsets = row["onsets"]
    assert [o["image"] for o in onsets] == images
    assert [o["planned_frame"] for o in onsets] == planned(seconds, row["refresh"]["period_ms"])
    assert on_planned_frames(onsets), onsets


def test_keys_order_triggers_and_a_display_not_required_1_to_1(
    open_page: OpenPage, tmp_path: Path
) -> None:
    page = open_page(study_with(tmp_path, PARAMETERS_TIMELINE) / "index.html")
    # 1: F during the bias does not count; F once the trigger is up does.
    wait_image(page, "bias")
    page.keyboard.press("f")
    wait_image(page, "trigger-", "^=")
    after_row(page, lambda: page.keyboard.press("f"))
    # 2: normal order; no key during the showing, so the prompt asks after it. J is none
    # of the choices. The window is made small meanwhile, for the third trial.
    page.wait_for_selector("#press", timeout=30000)
    page.keyboard.press("j")
    page.set_viewport_size({"width": 640, "height": 480})
    after_row(page, lambda: page.keyboard.press("f"))
    page.wait_for_function("window.finished === true", timeout=30000)
    first, second, third = plugin_rows(page)
    check_showing(first, ["bias", "trigger-1", "trigger-2"], ["0.8", "0.3", "0.3"])
    trigger_at = first["onsets"][1]["onset_ms"]
    assert first["response"] == "f" and 0 < first["rt"] < 5000
    assert first["rt"] + trigger_at > 0.8 * 1000 - 20  # timed from the trigger, pressed after it
    check_showing(second, ["trigger-1", "trigger-2", "bias"], ["0.1", "0.2", "0.2"])
    assert second["order"] == "normal" and second["response"] == "f"
    assert second["rt"] >= 500 - 20  # the showing (0.5 s from the first trigger) came first
    assert second["window"] == [1000, 760] and second["one_to_one"] is True
    # 3: shown although not 1:1, and the data says so.
    check_showing(third, ["bias", "trigger-1", "trigger-2"], ["0.1", "0.1", "0.1"])
    assert third["one_to_one"] is False and third["refused"] is False
    assert third["window"] == [640, 480]
    assert "smaller than the image" in third["fit_problems"][0]
    assert third["response"] is None and third["rt"] is None
    assert page.errors == []


def test_jspsychs_visual_simulation_shows_and_answers(open_page: OpenPage, tmp_path: Path) -> None:
    page = open_page(study_with(tmp_path, SIMULATED_TIMELINE) / "index.html")
    page.wait_for_function("window.finished === true", timeout=30000)
    text, keys = plugin_rows(page)
    for row in (text, keys):
        check_showing(row, ["bias", "trigger-1", "trigger-2"], ["0.1", "0.1", "0.1"])
        assert row["rt"] > 0
    assert text["response"] == ""
    assert keys["response"] in ("f", "j")
    assert page.errors == []


JATOS = """
window.jatos = {
  onLoad: (callback) => setTimeout(callback, 0),
  endStudy: (data) => { window.sentToJatos = data; return Promise.resolve(); },
};
"""


def test_on_jatos_the_data_goes_to_jatos(open_page: OpenPage, tmp_path: Path) -> None:
    folder = tmp_path / "jatos"
    short = ["--bias-seconds", "0.1", "--trigger-seconds", "0.1", "--refresh-samples", "10"]
    assert main(["jspsych", "experiment-red-f3", *short, "-o", str(folder)]) == 0
    page: Page = open_page(folder / "index.html")
    downloads: list[Download] = []
    page.on("download", downloads.append)
    page.add_init_script(JATOS)
    page.reload()
    space(page, "#jspsych-fullscreen-btn")
    space(page, "#jspsych-survey-html-form")
    answer(page, "red")
    page.wait_for_function("typeof window.sentToJatos === 'string'", timeout=30000)
    sent = json.loads(page.evaluate("window.sentToJatos"))
    assert len(sent) == rows(page)
    assert [r["response"] for r in sent if r["trial_type"] == "afterimage"] == ["red"]
    page.wait_for_timeout(300)
    assert downloads == []  # on JATOS nothing is downloaded
    assert page.errors == []


def test_an_image_that_cannot_be_loaded_is_said_on_screen(
    open_page: OpenPage, tmp_path: Path
) -> None:
    """Without jsPsych's preload (which would say the study failed to load), the trial
    itself says which image it could not decode, and no row is saved."""
    folder = tmp_path / "broken"
    assert main(["jspsych", "experiment-red-f3", "--refresh-samples", "10", "-o", str(folder)]) == 0
    (folder / "stimuli" / "experiment-red-f3" / "trigger-1.png").unlink()
    (folder / "timeline.js").write_text(
        "const jsPsych = initJsPsych(); window.jsPsych = jsPsych;\n"
        'afterimageTools.start(jsPsych, [afterimageTools.trial("experiment-red-f3")]);\n',
        encoding="utf-8",
    )
    page = open_page(folder / "index.html")
    page.wait_for_selector("text=This trial cannot run", timeout=30000)
    said = page.inner_text(".jspsych-afterimage")
    assert said.startswith("This trial cannot run: the image trigger-1 cannot be decoded"), said
    assert plugin_rows(page) == []
    # A parameter the plugin cannot take, likewise.
    (folder / "timeline.js").write_text(
        "const jsPsych = initJsPsych(); window.jsPsych = jsPsych;\n"
        "afterimageTools.start(jsPsych, [afterimageTools.trial('experiment-red-f3',"
        " { order: 'reverse' })]);\n",
        encoding="utf-8",
    )
    page.reload()
    page.wait_for_selector("text=This trial cannot run", timeout=30000)
    said = page.inner_text(".jspsych-afterimage")
    assert said == (
        'This trial cannot run: afterimage: order "reverse" is not one of afterimage, normal'
    )


COLOUR_TIMELINE = """
const jsPsych = initJsPsych();
window.jsPsych = jsPsych;
const s = Object.values(afterimageStudy.stimuli)[0];
jsPsych.run([{ type: jsPsychAfterimage, bias: s.bias, triggers: s.triggers, surround: s.surround,
               bias_seconds: 0.1, trigger_seconds: 20, response: "keys", choices: ["f"],
               refresh_samples: 10 }]).then(() => { window.finished = true; });
"""


def test_a_colour_study_shows_its_surround_in_colour(open_page: OpenPage, tmp_path: Path) -> None:
    """The trigger stays up until F (a long trigger: a busy machine's polling sees it)."""
    folder = tmp_path / "study"
    preset = ["colour-red-word-seen-in-cyan", "--bias-seconds", "1"]
    assert main(["jspsych", *preset, "-o", str(folder)]) == 0
    (folder / "timeline.js").write_text(COLOUR_TIMELINE, encoding="utf-8")
    page = open_page(folder / "index.html")
    wait_image(page, "trigger-", "^=")
    surround = page.evaluate("Object.values(afterimageStudy.stimuli)[0].surround")
    shown = page.evaluate(f"getComputedStyle(document.querySelector('{PLUGIN_ROOT}')).background")
    red, green, blue = (int(surround[i : i + 2], 16) for i in (1, 3, 5))
    assert len({red, green, blue}) > 1 and f"rgb({red}, {green}, {blue})" in shown
    after_row(page, lambda: page.keyboard.press("f"))
    [row] = plugin_rows(page)
    assert row["surround"] == surround  # the data records it as given
