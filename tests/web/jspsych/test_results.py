"""`experiment analyse` on jsPsych's data: which rows are trials (the plugin's, not a
repeat, not a refusal), jsPsych's CSV as it comes and as a spreadsheet saves it again, its
JSON, and JATOS' result files of several components one after another."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

import pytest

from afterimage_video.errors import InputError
from afterimage_video.web.analysis import analyse, analysis_document, read_rows


def showing(
    participant: str, condition: str, stimulus: str, response: Any, **more: Any
) -> dict[str, Any]:
    return {
        "trial_type": "afterimage",
        "participant": participant,
        "condition": condition,
        "block": "experiment",
        "stimulus": stimulus,
        "target": stimulus,
        "response": response,
        "repeat": False,
        "refused": False,
        "rt": None if response is None else 1500.5,
        "onsets": [{"image": "bias", "frame": 0}],
        **more,
    }


def session(participant: str, condition: str, answers: dict[str, str]) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = [
        {"trial_type": "survey-html-form", "response": {"participant": participant}},
        showing(participant, condition, "light", None, block="familiarisation", target=""),
    ]
    for stimulus, given in answers.items():
        rows.append(showing(participant, condition, stimulus, "", repeat=True))  # unsure
        rows.append(showing(participant, condition, stimulus, given))
    return rows


SESSIONS = [
    session("P1", "afterimage", {"light": "light", "hello": "HELLO!"}),
    session("P2", "afterimage", {"light": "lght", "hello": "hello"}),
    session("P3", "normal", {"light": "", "hello": "smudges"}),
    session("P4", "normal", {"light": "=1+1", "hello": "'hello"}),
]
# The same trials as the experiment page's rows.
PAGE_ROWS = [
    {k: row[k] for k in ("participant", "condition", "block", "stimulus", "target")}
    | {"answer": row["response"]}
    for rows in SESSIONS
    for row in rows
    if row["trial_type"] == "afterimage" and not row["repeat"] and row["block"] == "experiment"
]


def jspsych_csv(rows: list[dict[str, Any]]) -> str:
    """As jsPsych's JSON2CSV writes it: every column any row has, every cell quoted, objects
    and null as JSON."""
    columns = list(dict.fromkeys(key for row in rows for key in row))

    def cell(value: Any) -> str:
        text = json.dumps(value) if isinstance(value, dict | list) or value is None else value
        text = str(text).lower() if isinstance(value, bool) else str(text)
        return '"' + text.replace('"', '""') + '"'

    lines = [",".join(f'"{c}"' for c in columns)]
    lines += [",".join(cell(row[c]) if c in row else '""' for c in columns) for row in rows]
    return "\r\n".join(lines) + "\r\n"


def analysed(paths: list[Path]) -> dict[str, Any]:
    return analysis_document(analyse([t for p in paths for t in read_rows(p)]))


@pytest.fixture
def expected(tmp_path: Path) -> dict[str, Any]:
    page = tmp_path / "page.json"
    page.write_text(json.dumps(PAGE_ROWS), encoding="utf-8")
    return analysed([page])


def test_the_page_rows_give_the_analysis_the_paper_does(expected: dict[str, Any]) -> None:
    assert expected["conditions"]["afterimage"]["participants"] == {"P1": 100.0, "P2": 50.0}
    assert expected["conditions"]["normal"]["participants"] == {"P3": 0.0, "P4": 50.0}
    assert expected["welch_t"] is not None


def test_jspsych_json_and_csv_give_the_same_analysis(
    tmp_path: Path, expected: dict[str, Any]
) -> None:
    paths = []
    for k, rows in enumerate(SESSIONS):
        as_json = tmp_path / f"s{k}.json"
        as_json.write_text(json.dumps(rows), encoding="utf-8")
        as_csv = tmp_path / f"s{k}.csv"
        as_csv.write_text(jspsych_csv(rows), encoding="utf-8")
        paths += [as_json]
        assert analysed([as_csv]) == analysed([as_json])
    assert analysed(paths) == expected


def test_a_csv_a_spreadsheet_saved_again_with_semicolons(
    tmp_path: Path, expected: dict[str, Any]
) -> None:
    rows = [row for rows in SESSIONS for row in rows]
    table = list(csv.reader(io.StringIO(jspsych_csv(rows), newline="")))
    out = io.StringIO()
    csv.writer(out, delimiter=";").writerows(table)
    path = tmp_path / "resaved.csv"
    path.write_text("\ufeff" + out.getvalue(), encoding="utf-8")
    assert analysed([path]) == expected


@pytest.mark.parametrize("between", ["\n", "", "\r\n\r\n"])
def test_a_jatos_result_file_of_several_components(
    tmp_path: Path, expected: dict[str, Any], between: str
) -> None:
    path = tmp_path / "jatos_results_data.txt"
    path.write_text(between.join(json.dumps(rows) for rows in SESSIONS), encoding="utf-8")
    assert analysed([path]) == expected


def test_an_answer_is_read_as_typed_in_jspsych_data(tmp_path: Path) -> None:
    """jsPsych guards no cell, so none is un-guarded: "'hello" stays what P4 typed."""
    path = tmp_path / "p4.csv"
    path.write_text(jspsych_csv(SESSIONS[3]), encoding="utf-8")
    answers = [t.answer for t in read_rows(path) if t.block == "experiment"]
    assert answers == ["=1+1", "'hello"]


def test_a_refused_showing_is_no_trial(tmp_path: Path) -> None:
    rows = [*SESSIONS[0], showing("P1", "afterimage", "extra", None, refused=True)]
    path = tmp_path / "refused.json"
    path.write_text(json.dumps(rows), encoding="utf-8")
    assert [t.stimulus for t in read_rows(path) if t.block == "experiment"] == ["light", "hello"]


def test_jspsych_data_without_participants_is_refused_naming_the_row(tmp_path: Path) -> None:
    rows = [{k: v for k, v in row.items() if k != "participant"} for row in SESSIONS[0]]
    path = tmp_path / "generic.json"
    path.write_text(json.dumps(rows), encoding="utf-8")
    with pytest.raises(InputError, match=r"generic\.json: \[3\]: no 'participant'"):
        read_rows(path)
    broken = tmp_path / "broken.txt"
    broken.write_text(json.dumps(SESSIONS[0]) + "\n[{", encoding="utf-8")
    with pytest.raises(InputError, match=r"broken\.txt: not JSON"):
        read_rows(broken)
