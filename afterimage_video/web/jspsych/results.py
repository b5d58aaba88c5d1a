"""jsPsych's data as the analysis reads it: the CSV and JSON of ``jsPsych.data.get().csv()``
and ``.json()``, and JATOS' result files (one such JSON array per component's result, one
after another in a file, whitespace or nothing between them).

A study written by ``experiment ... --jspsych`` saves one row a showing, ``trial_type``
"afterimage", with the participant, condition, block, stimulus, target and the answer in
``response``. A showing the participant asked to see again (``repeat`` true) is not an
answer, nor one the display could not show (``refused`` true), nor one that asked for no
response (the familiarisation's: ``rt`` null); every other row of the plugin is a trial,
as a row of the experiment page's results is. Rows of other plugins
(the setup form, screens, a questionnaire) are left out. The cells are read as jsPsych
writes them: jsPsych quotes every cell and guards none, so none is un-guarded (unlike the
page's CSV, see analysis.as_typed).
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

PLUGIN = "afterimage"
_COPIED = ("participant", "condition", "block", "stimulus", "target")


def jspsych_delimiter(text: str, delimiters: Sequence[str]) -> str | None:
    """The delimiter of a jsPsych table's header (with trial_type and response), or None if
    the table is none of jsPsych's."""
    first = text.splitlines()[0] if text else ""
    for delimiter in delimiters:
        try:
            header = next(csv.reader([first], delimiter=delimiter), [])
        except csv.Error:
            continue
        cells = {cell.strip() for cell in header}
        if {"trial_type", "response"} <= cells:
            return delimiter
    return None


def _true(value: Any) -> bool:
    return value is True or (isinstance(value, str) and value.strip().lower() == "true")


def _none(value: Any) -> bool:
    """jsPsych's null: JSON's, or as its CSV writes it."""
    return value is None or (isinstance(value, str) and value.strip() in ("", "null"))


def answer_row(row: Mapping[str, Any]) -> dict[str, Any] | None:
    """A plugin row as a results row (participant, condition, block, stimulus, target,
    answer), or None if it is no answer: another plugin's row, a repeat, a refusal, or a
    showing that asked for none (its rt is null; a CSV cell "null" could be typed, an rt
    cannot)."""
    if row.get("trial_type") != PLUGIN or _true(row.get("repeat")) or _true(row.get("refused")):
        return None
    if _none(row.get("rt")):
        return None
    converted = {name: row[name] for name in _COPIED if name in row}
    converted.setdefault("target", "")
    response = row.get("response")
    converted["answer"] = "" if response is None else response
    return converted


def table_answers(text: str, delimiter: str) -> Iterator[tuple[int, dict[str, Any]]]:
    """The answers of a jsPsych CSV, with the line each ends on."""
    reader = csv.DictReader(io.StringIO(text, newline=""), delimiter=delimiter)
    for row in reader:
        cells = {str(key).strip(): value for key, value in row.items() if key is not None}
        found = answer_row(cells)
        if found is not None:
            yield reader.line_num, found


def json_values(text: str) -> list[Any]:
    """Every JSON value in the text, one after another (JATOS writes each component's
    result data so); raises json.JSONDecodeError where one does not parse."""
    decoder = json.JSONDecoder()
    values: list[Any] = []
    position = 0
    while True:
        while position < len(text) and text[position] in " \t\r\n":
            position += 1
        if position == len(text):
            return values
        value, position = decoder.raw_decode(text, position)
        values.append(value)


def is_jspsych_data(value: Any) -> bool:
    """A list of jsPsych's trial rows (each has a trial_type)."""
    return (
        isinstance(value, list)
        and bool(value)
        and all(isinstance(row, dict) and "trial_type" in row for row in value)
    )


def looks_like_json(text: str) -> bool:
    return text.lstrip()[:1] in ("[", "{")
