"""The paper's experiment as a jsPsych study (experiment paper --jspsych) in Chromium: whole
sessions driven with Space, R, Enter and the buttons, the same sessions on the experiment
page, and `experiment analyse` reading the same trials from jsPsych's CSV, its JSON, a
JATOS result file and the page's own download (tests/web/jspsych/test_results.py holds the
analysis of several participants, Welch's t-test included, to the same)."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from jspsych_helpers import after_row, answer, data, on_planned_frames, space
from pages_helpers import OpenPage, wait_state
from playwright.sync_api import Download, Page

from afterimage_video.cli.main import main
from afterimage_video.web.analysis import analyse, analysis_document, read_rows

pytestmark = pytest.mark.slow

SHORT = ["--bias-seconds", "0.1", "--trigger-seconds", "0.05"]
# The refresh measured over 10 frames, not 40, before every showing: the study's option.
FEW = ["--refresh-samples", "10"]
# Two sessions, one a condition: what each participant answers for each stimulus.
SESSIONS = {
    ("P1", "afterimage"): {"red": "  RED! ", "low": "lo", "light": "light", "hello": "hello"},
    ("P2", "normal"): {"red": "", "low": "smudges", "light": "a QR code", "hello": "HELLO"},
}


@pytest.fixture(scope="module")
def studies(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("studies")
    study = ["experiment", "paper", "--jspsych", *SHORT, *FEW]
    assert main([*study, "-o", str(folder / "jspsych")]) == 0
    assert main(["experiment", "paper", *SHORT, "-o", str(folder / "page.html")]) == 0
    return folder / "jspsych", folder / "page.html"


def current_stimulus(page: Page) -> str:
    page.wait_for_selector("#jspsych-afterimage-answer", timeout=30000)
    return str(page.evaluate("jsPsych.evaluateTimelineVariable('stimulus')"))


def jspsych_session(page: Page, folder: Path, participant: str, condition: str) -> None:
    answers = SESSIONS[(participant, condition)]
    page.goto(f"{(folder / 'index.html').as_uri()}?participant={participant}&condition={condition}")
    space(page, "#jspsych-fullscreen-btn")
    space(page, "#jspsych-survey-html-form")  # the familiarisation's instructions
    # Familiarisation: shown (P1: shown again, R), then the participant is used to it.
    if participant == "P1":
        page.wait_for_selector("#afterimage-again", timeout=30000)
        after_row(page, lambda: page.keyboard.press("r"))
    page.wait_for_selector("#afterimage-again", timeout=30000)
    after_row(page, lambda: page.keyboard.press("Space"))
    space(page, "#jspsych-survey-html-form")  # the dry runs' instructions
    answer(page, answers[current_stimulus(page)])
    # The second dry run: unsure once (shown again), then answered with the button.
    answer(page, "", "#jspsych-afterimage-repeat")
    answer(page, answers[current_stimulus(page)], "#jspsych-afterimage-submit")
    space(page, "#jspsych-survey-html-form")  # the break
    space(page, "#jspsych-survey-html-form")  # the experimental runs' instructions
    answer(page, answers[current_stimulus(page)])
    answer(page, answers[current_stimulus(page)])
    page.wait_for_selector("text=The session is complete", timeout=30000)


def advance(page: Page, act: Callable[[], None], state: str, screen: str | None = None) -> None:
    steps = page.evaluate("afterimage.steps")
    act()
    page.wait_for_function(
        "([steps, state, screen]) => afterimage.steps > steps && afterimage.state === state"
        " && (screen === null || afterimage.screen === screen)",
        arg=[steps, state, screen],
        timeout=30000,
    )


def page_session(page: Page, participant: str, condition: str) -> list[dict[str, Any]]:
    """The same session on the experiment page; its rows."""
    answers = SESSIONS[(participant, condition)]
    wait_state(page, "ready")
    page.fill("#participant", participant)
    page.select_option("#condition", condition)
    press = lambda key: lambda: page.keyboard.press(key)  # noqa: E731

    def reply(text: str, button: str = "#submit") -> Callable[[], None]:
        return lambda: (page.fill("#answer", text), page.click(button))[-1]

    advance(page, lambda: page.click("#start"), "waiting", "instructions")
    advance(page, press("Space"), "waiting", "used-to-it")
    if participant == "P1":
        advance(page, press("r"), "waiting", "used-to-it")
    advance(page, press("Space"), "waiting", "instructions")
    advance(page, press("Space"), "question")
    dry = page.evaluate("afterimage.orders.dry")
    advance(page, reply(answers[dry[0]]), "question")
    advance(page, reply("", "#repeat"), "question")
    advance(page, reply(answers[dry[1]]), "waiting", "break")
    advance(page, press("Space"), "waiting", "instructions")
    advance(page, press("Space"), "question")
    runs = page.evaluate("afterimage.orders.experiment")
    advance(page, reply(answers[runs[0]]), "question")
    advance(page, reply(answers[runs[1]]), "done")
    return list(page.evaluate("afterimage.results()"))


def trials_of(paths: list[Path]) -> list[tuple[str, ...]]:
    """The trials the analysis reads from the files, in a fixed order."""
    found = [t for p in paths for t in read_rows(p)]
    return sorted(
        (t.participant, t.condition, t.block, t.stimulus, t.target, t.answer) for t in found
    )


def analysed(paths: list[Path], block: str) -> dict[str, Any]:
    return analysis_document(analyse([t for p in paths for t in read_rows(p)], block))


# What the answers come to, in block "experiment": P1 recognised both words, P2 one ("HELLO").
PERCENT = {"P1": 100.0, "P2": 50.0}


@pytest.mark.parametrize(("participant", "condition"), list(SESSIONS))
def test_the_same_session_through_jspsych_and_the_page_analyses_alike(
    open_page: OpenPage,
    studies: tuple[Path, Path],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    participant: str,
    condition: str,
) -> None:
    """One participant a test (the two run side by side): the trials read from the page's
    CSV, from jsPsych's CSV and JSON, and from a JATOS result file are the same, so that
    every analysis of them is too."""
    folder, page_html = studies
    page = open_page(folder / "index.html")
    jspsych_session(page, folder, participant, condition)
    shown = [r for r in data(page) if r["trial_type"] == "afterimage"]
    # Every showing on its planned frames, in the condition's order and timing.
    first = "bias" if condition == "afterimage" else "trigger-1"
    for row in shown:
        assert row["participant"] == participant and row["condition"] == condition
        assert row["order"] == condition and row["onsets"][0]["image"] == first
        assert on_planned_frames(row["onsets"]), row["onsets"]
    blocks = [(r["block"], r["stimulus"], r["repeat"]) for r in shown]
    familiar = 2 if participant == "P1" else 1
    kinds = ["familiarisation"] * familiar + ["dry"] * 3 + ["experiment"] * 2
    assert [b for b, _, _ in blocks] == kinds
    assert [repeat for _, _, repeat in blocks[familiar:]] == [False, True, False, False, False]
    dry = [s for b, s, r in blocks if b == "dry" and not r]
    # The repeat shows the same stimulus again.
    assert blocks[familiar + 1][1] == blocks[familiar + 2][1] == dry[1]
    assert {r["refresh"]["samples"] for r in shown} == {10}
    exported_csv = page.evaluate("jsPsych.data.get().csv()")
    exported_json = page.evaluate("jsPsych.data.get().json()")
    assert page.errors == []

    on_page = open_page(page_html)
    downloads: list[Download] = []
    on_page.on("download", downloads.append)
    page_rows = page_session(on_page, participant, condition)
    # The same order for the same participant: the page's seeded shuffle, in both.
    order = {
        b: [r["stimulus"] for r in page_rows if r["block"] == b] for b in ("dry", "experiment")
    }
    assert dry == order["dry"]
    assert [s for b, s, _ in blocks if b == "experiment"] == order["experiment"]
    for _ in range(50):
        if len(downloads) == 2:
            break
        on_page.wait_for_timeout(100)
    [csv_download] = [d for d in downloads if d.suggested_filename.endswith(".csv")]
    from_page = tmp_path / csv_download.suggested_filename
    csv_download.save_as(from_page)

    as_csv, as_json = tmp_path / "jspsych.csv", tmp_path / "jspsych.json"
    as_csv.write_text(exported_csv, encoding="utf-8")
    as_json.write_text(exported_json, encoding="utf-8")
    # JATOS exports every component's result data one after another: here a questionnaire's.
    questionnaire = [{"trial_type": "survey-html-form", "response": {"age": "29"}}]
    jatos = tmp_path / "jatos_results.txt"
    jatos.write_text(f"{exported_json}\n{json.dumps(questionnaire)}\n", encoding="utf-8")
    expected = trials_of([from_page])
    assert len(expected) == 4
    for path in (as_csv, as_json, jatos):
        assert trials_of([path]) == expected, path.name
    for block in ("experiment", "dry"):
        assert analysed([as_csv], block) == analysed([from_page], block)
    # The command itself, on jsPsych's CSV and on the page's.
    printed = []
    for path in (as_csv, from_page):
        assert main(["experiment", "analyse", str(path), "--json", "--block", "dry"]) == 0
        printed.append(json.loads(capsys.readouterr().out))
    assert printed[0] == printed[1] == analysed([from_page], "dry")
    document = analysed([jatos], "experiment")
    assert document["conditions"][condition]["participants"] == {participant: PERCENT[participant]}
    # jsPsych's CSV as it comes: every cell quoted, objects as JSON.
    table = list(csv.DictReader(io.StringIO(exported_csv, newline="")))
    plugin = [row for row in table if row["trial_type"] == "afterimage"]
    assert json.loads(plugin[0]["onsets"])[0]["image"] == first
