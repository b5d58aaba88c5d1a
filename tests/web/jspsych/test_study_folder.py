"""`afterimage-video jspsych` and `experiment ... --jspsych`: the study folder's files, its
stills byte for byte, the data in study.js, and the rules of writing it: all or nothing,
never over a folder of another's or an edited one, never over an input."""

from __future__ import annotations

import hashlib
import json
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from clirun import run_main
from PIL import Image

from afterimage_video.cli.main import main

WORD = ["--text", "hello", "--rules", "f6", "--seed", "1"]
VENDORED = {
    "jspsych/jspsych.js",
    "jspsych/jspsych.css",
    "jspsych/plugin-afterimage.js",
    "jspsych/plugin-fullscreen.js",
    "jspsych/plugin-html-keyboard-response.js",
    "jspsych/plugin-instructions.js",
    "jspsych/plugin-preload.js",
    "jspsych/plugin-survey-html-form.js",
    "jspsych/versions.json",
    "jspsych/LICENSES.md",
}


def files_of(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def study_data(folder: Path) -> dict[str, Any]:
    text = (folder / "study.js").read_text(encoding="utf-8")
    found = re.search(r"window\.afterimageStudy = (\{.*\});\s*$", text, re.S)
    assert found is not None
    document: dict[str, Any] = json.loads(found.group(1))
    return document


def refused(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one error line of a run that must fail with status 2, no traceback."""
    status, _, err = run_main(argv, capsys)
    assert status == 2 and "Traceback" not in err
    return err.strip().splitlines()[-1]


def test_a_study_of_targets(tmp_path: Path) -> None:
    folder = tmp_path / "hello"
    stills = tmp_path / "stills"
    assert main(["jspsych", *WORD, "--trigger-seconds", "4.5", "-o", str(folder)]) == 0
    assert main(["render", *WORD, "--stills", str(stills)]) == 0
    assert files_of(folder) == VENDORED | {
        "index.html",
        "study.js",
        "study-tools.js",
        "timeline.js",
        "README.md",
        "afterimage-study.json",
        "stimuli/stimulus/bias.png",
        "stimuli/stimulus/trigger-1.png",
        "stimuli/stimulus/manifest.json",
    }
    for name in ("bias", "trigger-1"):  # the stills' own bytes
        written = (folder / "stimuli" / "stimulus" / f"{name}.png").read_bytes()
        assert written == (stills / f"{name}.png").read_bytes()
    data = study_data(folder)
    entry = data["stimuli"]["stimulus"]
    assert entry["bias"] == "stimuli/stimulus/bias.png"
    assert entry["triggers"] == ["stimuli/stimulus/trigger-1.png"]
    assert entry["timing"] == {"bias_seconds": 20, "trigger_seconds": [4.5], "order": "afterimage"}
    assert entry["manifest"]["target"] == "hello" and entry["manifest"]["seed"] == 1
    assert entry["manifest"]["rules"]["name"] == "f6"
    # The surround: the trigger's mean grey, which leaves no new afterimage after it.
    trigger = np.asarray(Image.open(stills / "trigger-1.png"), dtype=np.float64)
    assert entry["surround"] == int(np.floor(trigger.mean() + 0.5))
    assert data["refresh_samples"] == 40
    full = json.loads((folder / "stimuli" / "stimulus" / "manifest.json").read_text())
    assert len(full["targets"][0]) == 24  # the target grid's rows: the full manifest
    # Every script and style the page loads is one of the folder's own files.
    html = re.sub(
        r"<!--.*?-->", "", (folder / "index.html").read_text(encoding="utf-8"), flags=re.S
    )
    loaded = re.findall(r'<(?:script src|link rel="stylesheet" href)="([^"]+)"', html)
    assert loaded and all(name in files_of(folder) for name in loaded)
    assert "jatos.js" not in loaded  # only where the researcher makes it a tag (JATOS)
    # The marker records every file's SHA-256.
    marker = json.loads((folder / "afterimage-study.json").read_text())
    assert marker["command"] == "jspsych"
    assert set(marker["files"]) == files_of(folder) - {"afterimage-study.json"}
    for name, digest in marker["files"].items():
        assert hashlib.sha256((folder / name).read_bytes()).hexdigest() == digest


def test_presets_each_a_trial_and_the_same_bytes_again(tmp_path: Path) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    presets = ["experiment-red-f3", "experiment-low-f6-normal"]
    for folder in (first, second):
        assert main(["jspsych", *presets, "--bias-seconds", "2", "-o", str(folder)]) == 0
    assert files_of(first) == files_of(second)
    for name in files_of(first):
        assert (first / name).read_bytes() == (second / name).read_bytes(), name
    stimuli = study_data(first)["stimuli"]
    assert list(stimuli) == presets
    assert stimuli["experiment-low-f6-normal"]["timing"]["order"] == "normal"
    assert stimuli["experiment-red-f3"]["timing"]["bias_seconds"] == 2


def test_a_previous_study_is_replaced_but_an_edited_one_or_anothers_never(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "study"
    assert main(["jspsych", *WORD, "-o", str(folder)]) == 0
    assert main(["jspsych", *WORD, "--seed", "2", "-o", str(folder)]) == 0  # ours: replaced
    assert study_data(folder)["stimuli"]["stimulus"]["manifest"]["seed"] == 2
    timeline = folder / "timeline.js"
    timeline.write_text(timeline.read_text() + "// my edit\n")
    line = refused(["jspsych", *WORD, "-o", str(folder)], capsys)
    assert line == (
        f"afterimage-video: error: {folder}: timeline.js was changed since afterimage-video"
        " wrote it; the study folder is replaced whole: keep your version elsewhere, or give"
        " another folder"
    )
    assert timeline.read_text().endswith("// my edit\n")
    timeline.write_text(timeline.read_text().removesuffix("// my edit\n"))
    (folder / "data.csv").write_text("saved here\n")
    line = refused(["jspsych", *WORD, "-o", str(folder)], capsys)
    assert "holds data.csv, which afterimage-video did not write" in line
    other = tmp_path / "other"
    other.mkdir()
    (other / "notes.txt").write_text("mine")
    line = refused(["jspsych", *WORD, "-o", str(other)], capsys)
    assert "is not empty and holds no study written by afterimage-video" in line
    assert files_of(other) == {"notes.txt"}
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["jspsych", *WORD, "-o", str(empty)]) == 0


def test_a_failed_run_leaves_nothing_and_the_earlier_study_as_it_was(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "deep" / "study"
    line = refused(["jspsych", "--svg", str(tmp_path / "missing.svg"), "-o", str(folder)], capsys)
    assert not (tmp_path / "deep").exists()
    assert main(["jspsych", *WORD, "-o", str(folder)]) == 0
    before = {name: (folder / name).read_bytes() for name in files_of(folder)}
    line = refused(["jspsych", "--text", "hello", "--rules", "f9", "-o", str(folder)], capsys)
    assert "f9" in line
    assert {name: (folder / name).read_bytes() for name in files_of(folder)} == before
    assert sorted(p.name for p in folder.parent.iterdir()) == ["study"]  # no staging left


def test_an_input_inside_the_folder_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    folder = tmp_path / "study"
    assert main(["jspsych", *WORD, "-o", str(folder)]) == 0
    bias = folder / "stimuli" / "stimulus" / "bias.png"
    line = refused(["jspsych", "--image", str(bias), "-o", str(folder)], capsys)
    assert line == (
        f"afterimage-video: error: -o {folder}: holds the image {bias}, which this run reads;"
        " the study folder is replaced whole: give another folder, or move the input out of it"
    )
    assert bias.is_file()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--fps", "60"], "--fps is for video files; a jsPsych study shows the still images"),
        (["--loop", "2"], "--loop is for video files"),
        (["--card", "Look"], "--card is for video files"),
        ([], "no -o: give the study folder to write, -o DIR"),
        (["-o", "x.html"], "-o x.html: a jsPsych study is a folder; give -o DIR"),
        (["--refresh-samples", "5", "-o", "d"], "refresh samples 5 is outside 10..600"),
    ],
)
def test_what_a_study_cannot_take_is_refused(
    args: list[str], expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    line = refused(["jspsych", *WORD, *args], capsys)
    assert expected in line


def test_several_presets_with_targets_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    presets = ["experiment-red-f3", "experiment-low-f6"]
    line = refused(["jspsych", *presets, "--text", "x", "-o", "d"], capsys)
    assert line == (
        "afterimage-video: error: several presets with targets (--text, --svg, ...): give the"
        " presets or the targets"
    )


def test_the_papers_experiment_as_a_study(tmp_path: Path) -> None:
    folder = tmp_path / "paper"
    args = ["experiment", "paper", "--jspsych", "--bias-seconds", "2", "-o", str(folder)]
    assert main([*args, "--refresh-samples", "20"]) == 0
    data = study_data(folder)
    design = data["design"]
    names = [b["name"] for b in design["blocks"]]
    assert names == ["familiarisation", "dry", "break", "experiment"]
    assert [b["order"] for b in design["blocks"]] == ["fixed", "random", "fixed", "random"]
    assert design["timing"] == {
        "afterimage": {"bias_seconds": 2, "trigger_seconds": [5]},
        "normal": {"bias_seconds": 2, "trigger_seconds": [20]},
    }
    assert {name: s["target"] for name, s in design["stimuli"].items()} == {
        "chequer": "",
        "red": "red",
        "low": "low",
        "light": "light",
        "hello": "hello",
    }
    assert design["question"] == "Did you recognise a pattern? If so, what was it?"
    assert list(data["stimuli"]) == ["chequer", "red", "low", "light", "hello"]
    assert data["refresh_samples"] == 20
    timeline = (folder / "timeline.js").read_text(encoding="utf-8")
    assert "afterimageStudy.design" in timeline and "seededShuffle" in timeline
    marker = json.loads((folder / "afterimage-study.json").read_text())
    assert marker["command"] == "experiment --jspsych"


def test_experiment_options_that_go_with_jspsych_only(
    capsys: pytest.CaptureFixture[str],
) -> None:
    line = refused(["experiment", "paper", "--refresh-samples", "20", "-o", "x.html"], capsys)
    assert line == (
        "afterimage-video: error: --refresh-samples is for --jspsych; the page measures the"
        " refresh once"
    )
    line = refused(["experiment", "analyse", "r.csv", "--jspsych"], capsys)
    assert line == (
        "afterimage-video: error: experiment analyse prints its analysis; --jspsych is for"
        " the session"
    )


def test_a_colour_studys_surround_is_its_triggers_mean_colour(tmp_path: Path) -> None:
    """In colour each cone class adapts to its own mean: the surround is the trigger's mean
    colour, channel by channel, as the player's and the experiment page's are."""
    folder, stills = tmp_path / "study", tmp_path / "stills"
    preset = ["colour-red-word-seen-in-cyan", "--bias-seconds", "1"]
    assert main(["jspsych", *preset, "-o", str(folder)]) == 0
    assert main(["render", "colour-red-word-seen-in-cyan", "--stills", str(stills)]) == 0
    [entry] = study_data(folder)["stimuli"].values()
    trigger = np.asarray(Image.open(stills / "trigger-1.png"), dtype=np.float64)
    mean = [int(np.floor(value + 0.5)) for value in trigger.mean(axis=(0, 1))]
    assert len(set(mean)) > 1  # a colour, not a grey
    assert entry["surround"] == "#{:02x}{:02x}{:02x}".format(*mean)
