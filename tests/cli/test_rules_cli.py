"""`rules show`, `rules list` and custom rule-set files, through the command line."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from clirun import run_main
from errorlines import the_error_line
from paper_captions import CAPTIONS

# The JSON keys of the command-line contract (design.md).
CONTRACT_KEYS = {
    "name",
    "pairs",
    "levels",
    "trigger_ambiguous",
    "bias_ambiguous",
    "partially_ambiguous",
    "bias_mapping_scheme",
    "trigger_mapping_scheme",
    "bias_scrambling",
    "trigger_scrambling",
}


def run(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    return run_main(argv, capsys)


def show_json(name: str, capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    status, out, _ = run(["rules", "show", name, "--json"], capsys)
    assert status == 0
    document = json.loads(out)
    assert isinstance(document, dict)
    return document


# What the paper says of each rule set (Sections 2.4.1-2.4.3, Figures 4-10), as JSON values.
PAPER: dict[str, dict[str, Any]] = {
    "f1": {"trigger_ambiguous": True, "bias_ambiguous": False, "bias_mapping_scheme": [[2], [1]]},
    "f2": {"bias_ambiguous": True, "trigger_ambiguous": False,
           "bias_mapping_scheme": [[1, 2], [1, 2]]},
    "f3": {"partially_ambiguous": True, "bias_ambiguous": False, "trigger_ambiguous": False},
    "f4": {"bias_mapping_scheme": [[2], [1], [2], [1]],
           "trigger_mapping_scheme": [[1], [2], [1], [2]],
           "bias_scrambling": True, "trigger_scrambling": True},
    "f5": {"bias_scrambling": True, "bias_mapping_scheme": [[2], [1], [2], [1]],
           "trigger_ambiguous": True},
    "f6": {"bias_ambiguous": True, "trigger_scrambling": True,
           "trigger_mapping_scheme": [[1], [2], [1], [2]]},
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(PAPER))
def test_show_json_says_what_the_paper_says(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    document = show_json(name, capsys)
    assert set(document) >= CONTRACT_KEYS
    for key, value in PAPER[name].items():
        assert document[key] == value, key
    assert document["classification"] == CAPTIONS[name]
    assert document["name"] == name
    assert document["naive_model"]["consistent"] is True
    assert set(document["reasons"]) >= CONTRACT_KEYS - {
        "name", "pairs", "levels", "bias_mapping_scheme", "trigger_mapping_scheme"
    }  # fmt: skip


def test_show_json_pairs_and_levels(capsys: pytest.CaptureFixture[str]) -> None:
    # Section 2.4: f3 "will target three instead of two afterimage intensities".
    document = show_json("f3", capsys)
    assert document["levels"] == 3
    assert document["pairs"] == [[1, 0.37, 1], [0, 0.37, 2], [1, 0.63, 2], [0, 0.63, 3]]


@pytest.mark.parametrize("name", sorted(PAPER))
def test_show_text_has_every_property_with_a_reason(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, err = run(["rules", "show", name], capsys)
    assert status == 0 and err == ""
    assert f"in the paper's terms: {CAPTIONS[name]}\n" in out
    document = show_json(name, capsys)
    labels = {
        "trigger_ambiguous": "trigger-ambiguous",
        "bias_ambiguous": "bias-ambiguous",
        "partially_ambiguous": "partially ambiguous",
        "bias_scrambling": "bias-scrambling",
        "trigger_scrambling": "trigger-scrambling",
    }
    lines = out.splitlines()
    for key, label in labels.items():
        (line,) = [line for line in lines if line.startswith(f"  {label} ")]
        answer = "yes" if document[key] else "no"
        assert line.split()[len(label.split())] == answer, line
        assert document["reasons"][key] in line
    assert "naive model (Section 2.3): consistent" in out


def test_show_text_schemes_as_the_paper_prints_them(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run(["rules", "show", "f4"], capsys)
    assert "bias mapping scheme      ({2}, {1}, {2}, {1})" in out
    assert "trigger mapping scheme   ({1}, {2}, {1}, {2})" in out
    _, out, _ = run(["rules", "show", "f2"], capsys)
    assert "bias mapping scheme      ({1, 2}, {1, 2})" in out


def test_show_names_the_pair_that_breaks_ambiguity(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run(["rules", "show", "f6"], capsys)
    (line,) = [line for line in out.splitlines() if line.startswith("  trigger-ambiguous")]
    assert "trigger 0.25 leads only to a1, never to a2 (pair (0, 0.25) -> a1)" in line


def test_list_shows_every_builtin_with_its_kind(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(["rules", "list"], capsys)
    assert status == 0
    lines = out.splitlines()
    assert [line.split()[0] for line in lines] == ["f1", "f2", "f3", "f4", "f5", "f6"]
    for line in lines:
        assert CAPTIONS[line.split()[0]] in line
    assert "(1, 0.25) -> a1; (0, 0.25) -> a2" in lines[0]


# -- custom rule sets -------------------------------------------------------------------------


def write(tmp_path: Path, text: str, name: str = "mine.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_custom_rule_set_with_four_levels(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Any number of levels and pairs; this one fits the model: a1 < 0.2 < a2 < 0.4 < a3 = 0.5,
    # a4 = 0.9, and for each shared trigger the lighter bias gives the darker level.
    path = write(
        tmp_path,
        'name = "four"\n'
        "pairs = [[1, 0.2, 1], [0, 0.2, 2], [1, 0.4, 2], [0, 0.4, 3], [1, 0.6, 3],"
        " [0, 0.6, 4], [0.5, 0.5, 3], [0.9, 0.9, 4]]\n",
    )
    document = show_json(str(path), capsys)
    assert document["name"] == "four" and document["levels"] == 4
    assert document["bias_mapping_scheme"] == [[2, 3, 4], [3], [4], [1, 2, 3]]
    assert document["naive_model"]["consistent"] is True
    assert document["naive_model"]["level_ranges"] == [
        "a1 in (-inf, 0.2)",
        "a2 in (0.2, 0.4)",
        "a3 = 0.5",
        "a4 = 0.9",
    ]


def test_made_up_rule_set_breaking_prop1_is_reported_with_its_pairs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # f1 with its levels swapped: "one particular trigger intensity will give a darker
    # impression in the afterimage if and only if there has been retinal adaptation to a
    # lighter bias intensity" -- here the lighter bias gives the lighter level.
    path = write(tmp_path, "pairs = [[1, 0.25, 2], [0, 0.25, 1]]\n")
    status, out, err = run(["rules", "show", str(path)], capsys)
    assert status == 0
    assert "naive model (Section 2.3): CONTRADICTED" in out
    assert (
        "pairs (1, 0.25) -> a2 and (0, 0.25) -> a1 break Prop. 1: with the same trigger 0.25,"
        " the lighter bias 1 must give a strictly darker afterimage than bias 0, but a2 is"
        " lighter than a1"
    ) in out
    assert err.startswith("afterimage-video: warning: rule set 'mine' contradicts")
    document = show_json(str(path), capsys)
    model = document["naive_model"]
    assert model["consistent"] is False
    (contradiction,) = model["contradictions"]
    assert contradiction["rule"] == "Prop. 1"
    assert contradiction["pairs"] == [[1, 0.25, 2], [0, 0.25, 1]]


BAD_FILES = [
    # (file text, what the message must say besides the file name)
    ("pairs = [[1.5, 0.25, 1], [0, 0.25, 2]]\n", ["pair 1", "[1.5, 0.25, 1]", "outside [0, 1]"]),
    ("pairs = [[1, -0.1, 1], [0, 0.25, 2]]\n", ["pair 1", "trigger -0.1", "outside [0, 1]"]),
    (
        "pairs = [[1, 0.25, 1], [0, 0.25, 2], [1, 0.25, 1]]\n",
        ["pair 3 (1, 0.25) -> a1 is listed twice (first as pair 1)", "list each pair once"],
    ),
    (
        "pairs = [[1, 0.25, 1], [0, 0.25, 2], [1, 0.25, 2]]\n",
        ["pair 1 (1, 0.25) -> a1", "pair 3 (1, 0.25) -> a2", "a rule set is a function"],
    ),
    (
        "pairs = [[1, 0.25, 1], [0, 0.25, 3]]\n",
        ["no pair produces a2", "pair 2 (0, 0.25) -> a3", "surjective"],
    ),
    ("pairs = [[1, 0.25, 1], [0, 0.3, 1]]\n", ["every pair gives a1", "at least 2"]),
    ("pairs = [[1, 0.25, 1], [0, 0.25]]\n", ["pair 2", "[bias, trigger, level]"]),
    ("pairs = [[1, 0.25, 1], [0, 0.25, 1.5]]\n", ["pair 2", "level 1.5", "whole number"]),
    ('pairs = [[1, 0.25, 1], [0, "dark", 2]]\n', ["pair 2", 'trigger "dark" is not a number']),
    (
        "pairs = [[1, 0.25, 1], [0, 0.251, 2]]\n",
        ["0.25 and 0.251 both display as grey 64", "pair 1 (1, 0.25) -> a1", "pair 2 (0, 0.251)"],
    ),
    ("pairs = []\n", ["non-empty list"]),
    ("name = 'x'\n", ["missing key 'pairs'"]),
    ("pairs = [[1, 0.25, 1], [0, 0.25, 2]]\nlevels = 2\n", ["unknown key 'levels'"]),
    ("pairs = [[1, 0.25, 1]\n", ["not a valid TOML file"]),
]


@pytest.mark.parametrize(("text", "needles"), BAD_FILES)
def test_bad_rule_set_files_are_refused_naming_file_pair_and_rule(
    text: str, needles: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, text)
    status, out, err = run(["rules", "show", str(path)], capsys)
    assert status == 2 and out == ""
    last = the_error_line(err)
    assert last.startswith(f"afterimage-video: error: {path}: ")
    for needle in needles:
        assert needle in last, (needle, last)
    assert "Traceback" not in err


def test_unknown_rule_set_name(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(["rules", "show", "f7"], capsys)
    assert status == 2
    assert "unknown rule set 'f7': use one of f1, f2, f3, f4, f5, f6" in err
