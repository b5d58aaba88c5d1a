"""The experiment's results analysed as Section 3.3 does.

The measure is the paper's: per participant, the % of trials whose complete
word was recognised (the answer, case-insensitive, with surrounding spaces and
punctuation ignored, is the target word; a letter or a part of the word counts
as nothing). Per condition the mean of those percentages; the two conditions
compared by the two-sample heteroskedastic (Welch) t-test on the percentages,
as the paper did, and by Fisher's exact test on the trial counts. Both tests
are scipy.stats', imported only here.

Results are the files the experiment page downloads (CSV, or JSON with its
`rows`), or a JSON list of such rows: only participant, condition, block,
stimulus, target and answer are read; `correct` is worked out again from the
answer, so that answers transcribed from paper forms count the same way. The
data of a jsPsych study (experiment --jspsych) is read too, as jsPsych saves it
(CSV or JSON) and as JATOS exports it: web/jspsych/results.py says which rows
count.

A table may also come back from a spreadsheet: saved as CSV (UTF-8, with or
without a byte-order mark) or as "Unicode text" (UTF-16 with its mark, often
tab-separated, often named .txt), its cells separated by commas, semicolons or
tabs, whichever the header row is written with. Any other encoding is refused
by name, never guessed. The page guards every cell that a spreadsheet would
run as a formula (one starting with =, +, -, @, a tab or a CR) with a leading
apostrophe (engine.js csvField, as OWASP advises); `as_typed` takes it off
again, so every value comes back as it was typed.
"""

from __future__ import annotations

import codecs
import csv
import io
import json
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError
from afterimage_video.printable import printable
from afterimage_video.sourcefile import read_limited
from afterimage_video.web.design import CONDITIONS
from afterimage_video.web.jspsych import results as jspsych

MAX_RESULTS_BYTES = 64 * 1024 * 1024
# The columns of a results file as the experiment page writes it (web/experiment.js),
# and the ones the analysis reads.
COLUMNS = (
    "participant",
    "condition",
    "block",
    "trial",
    "stimulus",
    "rules",
    "target",
    "answer",
    "correct",
    "repeats",
    "timing",
)
FIELDS = ("participant", "condition", "block", "stimulus", "target", "answer")
# Letters and digits in any script end the stripping; all else around them goes.
_SURROUNDING = re.compile(r"^[\W_]+|[\W_]+$")


@dataclass(frozen=True)
class Trial:
    participant: str
    condition: str
    block: str
    stimulus: str
    target: str
    answer: str

    @property
    def recognised(self) -> bool:
        return recognised(self.answer, self.target)


def normalised(text: str) -> str:
    return _SURROUNDING.sub("", text).lower()


def recognised(answer: str, target: str) -> bool:
    """The paper's strict measure: the complete word, nothing less."""
    return normalised(answer) == normalised(target)


def _trial(row: Any, where: str) -> Trial:
    if not isinstance(row, Mapping):
        message = f"{where}: a row must be a table of {', '.join(FIELDS)}"
        raise InputError(message)
    missing = [name for name in FIELDS if name not in row]
    if missing:
        message = f"{where}: no {missing[0]!r}; a results row has {', '.join(FIELDS)}"
        raise InputError(message)
    values = {name: row[name] for name in FIELDS}
    if values["answer"] is None:  # a JSON null: no answer given
        values["answer"] = ""
    wrong = [name for name, value in values.items() if not isinstance(value, str)]
    if wrong:
        message = f"{where}: {wrong[0]!r} is {values[wrong[0]]!r}, not text"
        raise InputError(message)
    if values["condition"] not in CONDITIONS:
        message = f"{where}: condition {values['condition']!r} is not one of {CONDITIONS}"
        raise InputError(message)
    return Trial(**values)


def results_text(data: bytes, path: Path) -> str:
    """The text of a results file: UTF-8 (a byte-order mark or none) or UTF-16 with its
    mark, as spreadsheets save them; anything else is refused, naming the byte."""
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        codec, name = "utf-16", "UTF-16"
    else:
        codec, name = "utf-8-sig", "UTF-8"
    advice = (
        "save the results as CSV UTF-8 or Unicode text (UTF-16), or give the experiment"
        " page's own file"
    )
    try:
        text = data.decode(codec)
    except UnicodeDecodeError as error:
        message = f"{path}: not {name} text (byte {error.start + 1}); {advice}"
        raise InputError(message) from None
    if "\0" in text:  # no text holds NUL: UTF-16 without its mark, or no text at all
        where = text.index("\0") + 1
        message = f"{path}: not {name} text (a NUL at character {where:,}); {advice}"
        raise InputError(message)
    return text


# What a spreadsheet's "save as" separates cells with, in the order tried.
DELIMITERS = {",": "commas", ";": "semicolons", "\t": "tabs"}
# A cell a spreadsheet would run as a formula starts with one of these (OWASP's list);
# the page writes such a cell, and one that starts with the guard itself, after a guard.
FORMULA_STARTS = "=+-@\t\r"
GUARD = "'"


def as_typed(cell: str) -> str:
    """A cell of the page's CSV as it was typed: the guard the page put before a cell that
    would be a formula (or that starts with the guard) taken off, any other cell as it is."""
    guarded = len(cell) > 1 and cell[0] == GUARD and cell[1] in FORMULA_STARTS + GUARD
    return cell[1:] if guarded else cell


def _header_delimiter(text: str, path: Path) -> str:
    """The delimiter the header row is written with: the one that finds the most of the
    columns read (FIELDS); a header without them all is refused, naming what is missing."""
    first = text.splitlines()[0] if text else ""
    found: dict[str, set[str]] = {}
    for delimiter in DELIMITERS:
        try:
            header = next(csv.reader([first], delimiter=delimiter), [])
        except csv.Error:
            header = []
        found[delimiter] = {as_typed(cell).strip() for cell in header} & set(FIELDS)
    best = max(DELIMITERS, key=lambda delimiter: len(found[delimiter]))
    if len(found[best]) == len(FIELDS):
        return best
    columns = ", ".join(FIELDS)
    if not found[best]:
        separated = ", ".join(DELIMITERS.values())
        message = (
            f"{path}: line 1 is no header of results: it names none of the columns {columns}"
            f" (separated by {separated})"
        )
    else:
        missing = next(name for name in FIELDS if name not in found[best])
        message = f"{path}: line 1: no column {missing!r}; a results table has {columns}"
    raise InputError(message)


def table_rows(text: str, path: Path) -> list[Trial]:
    """The trials of a results table: the page's CSV, or a spreadsheet's CSV or tab-separated
    text, its cells as typed (see as_typed)."""
    found = jspsych.jspsych_delimiter(text, tuple(DELIMITERS))
    if found is not None:
        rows = jspsych.table_answers(text, found)
        return [_trial(row, f"{path}: line {line}") for line, row in rows]
    delimiter = _header_delimiter(text, path)
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)
    trials = []
    try:
        header = [as_typed(cell).strip() for cell in next(reader)]
        for row in reader:
            if not any(cell.strip() for cell in row):
                continue  # a blank line, or a row of empty cells a spreadsheet left
            where = f"{path}: line {reader.line_num}"
            if len(row) < len(header):  # a spreadsheet drops a row's empty last cells
                row = [*row, *[""] * (len(header) - len(row))]
            cells = {name: as_typed(cell) for name, cell in zip(header, row, strict=False)}
            trials.append(_trial(cells, where))
    except csv.Error as error:
        message = f"{path}: line {reader.line_num}: not a readable table: {error}"
        raise InputError(message) from None
    return trials


TABLE_SUFFIXES = (".csv", ".tsv", ".txt")


def read_rows(path: Path) -> list[Trial]:
    """The trials of one results file: a table (.csv, .tsv, .txt) or JSON, by its suffix."""
    suffix = path.suffix.lower()
    if suffix not in (*TABLE_SUFFIXES, ".json"):
        message = (
            f"{path}: results are .csv or .json files (or a spreadsheet's .tsv or .txt),"
            f" not {suffix or 'no suffix'}"
        )
        raise InputError(message)
    text = results_text(read_limited(path, MAX_RESULTS_BYTES, "results", InputError), path)
    # A JATOS result file is JSON whatever its suffix (often .txt).
    if suffix in TABLE_SUFFIXES and not jspsych.looks_like_json(text):
        return table_rows(text, path)
    try:
        documents = jspsych.json_values(text)
    except json.JSONDecodeError as error:
        message = f"{path}: not JSON ({error.msg}, line {error.lineno})"
        raise InputError(message) from None
    trials = []
    for k, document in enumerate(documents):
        where = f"{path}: " if len(documents) == 1 else f"{path}: value {k + 1}: "
        trials += _document_trials(document, where)
    return trials


def _document_trials(document: Any, where: str) -> list[Trial]:
    """The trials of one JSON value: the page's document or list of rows, or jsPsych's."""
    if jspsych.is_jspsych_data(document):
        answers = [(k, jspsych.answer_row(row)) for k, row in enumerate(document)]
        return [_trial(row, f"{where}[{k}]") for k, row in answers if row is not None]
    rows = document.get("rows") if isinstance(document, dict) else document
    if not isinstance(rows, list):
        message = (
            f"{where}give the page's results document (with 'rows'), a list of rows, or"
            " jsPsych's data"
        )
        raise InputError(message)
    return [_trial(row, f"{where}rows[{k}]") for k, row in enumerate(rows)]


@dataclass(frozen=True)
class Welch:
    t: float
    df: float
    p: float


@dataclass(frozen=True)
class Analysis:
    block: str
    percents: Mapping[str, Mapping[str, float]]  # condition -> participant -> %
    counts: Mapping[str, Mapping[str, tuple[int, int]]]  # stimulus -> condition -> (hits, n)
    welch: Welch | None  # None: a condition has fewer than two participants, or no variance
    fisher_p: float | None  # None where a condition has no trials

    def mean_percent(self, condition: str) -> float | None:
        values = list(self.percents.get(condition, {}).values())
        return sum(values) / len(values) if values else None


def _check_once(trials: Sequence[Trial]) -> None:
    """One condition a participant, one trial a stimulus: a file given twice is refused."""
    seen: dict[str, str] = {}
    pairs: set[tuple[str, str]] = set()
    for trial in trials:
        condition = seen.setdefault(trial.participant, trial.condition)
        if condition != trial.condition:
            message = (
                f"participant {trial.participant!r} has trials under both {condition} and"
                f" {trial.condition} viewing; the design gives each participant one condition"
            )
            raise InputError(message)
        pair = (trial.participant, trial.stimulus)
        if pair in pairs:
            message = (
                f"participant {trial.participant!r} has stimulus {trial.stimulus!r} twice in"
                f" block {trial.block!r}: is a results file given twice?"
            )
            raise InputError(message)
        pairs.add(pair)


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def analyse(trials: Iterable[Trial], block: str = "experiment") -> Analysis:
    from scipy import stats  # only here: the page commands start without it

    chosen = [trial for trial in trials if trial.block == block]
    if not chosen:
        message = f"no trials in block {block!r}; --block names the block to analyse"
        raise InputError(message)
    _check_once(chosen)
    hits: dict[str, dict[str, list[bool]]] = {}
    counts: dict[str, dict[str, tuple[int, int]]] = {}
    for trial in chosen:
        hits.setdefault(trial.condition, {}).setdefault(trial.participant, []).append(
            trial.recognised
        )
        done, total = counts.setdefault(trial.stimulus, {}).get(trial.condition, (0, 0))
        counts[trial.stimulus][trial.condition] = (done + trial.recognised, total + 1)
    percents = {
        condition: {p: 100 * sum(marks) / len(marks) for p, marks in sorted(people.items())}
        for condition, people in sorted(hits.items())
    }
    groups = [list(percents.get(condition, {}).values()) for condition in CONDITIONS]
    welch = None
    # Two or more a group, and not both without variance (then t is 0 / 0).
    varied = any(len(set(group)) > 1 for group in groups)
    if all(len(group) >= 2 for group in groups) and varied:
        result = stats.ttest_ind(groups[0], groups[1], equal_var=False)
        welch = Welch(float(result.statistic), float(result.df), float(result.pvalue))
    fisher_p = None
    table = []
    for condition in CONDITIONS:
        marks = [m for people in [hits.get(condition, {})] for ms in people.values() for m in ms]
        table.append([sum(marks), len(marks) - sum(marks)])
    if all(sum(row) for row in table):
        fisher_p = float(stats.fisher_exact(table).pvalue)
    return Analysis(block, percents, counts, welch, fisher_p)


def analysis_document(analysis: Analysis) -> dict[str, Any]:
    welch = analysis.welch
    return {
        "block": analysis.block,
        "conditions": {
            condition: {
                "participants": dict(analysis.percents.get(condition, {})),
                "mean_percent": analysis.mean_percent(condition),
            }
            for condition in CONDITIONS
        },
        "stimuli": {
            stimulus: {
                condition: {"recognised": hit, "trials": total}
                for condition, (hit, total) in sorted(by_condition.items())
            }
            for stimulus, by_condition in sorted(analysis.counts.items())
        },
        "welch_t": None
        if welch is None
        else {"t": _finite(welch.t), "df": _finite(welch.df), "p": _finite(welch.p)},
        "fisher_exact": None if analysis.fisher_p is None else {"p": analysis.fisher_p},
    }


def _number(value: float | None, digits: int) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def analysis_table(analysis: Analysis) -> str:
    """The analysis as text; names from the results escaped here already (see printable),
    so that the columns line up as the terminal shows them."""
    lines = [f"block {analysis.block!r}: % of trials whose complete word was recognised", ""]
    for condition in CONDITIONS:
        people = analysis.percents.get(condition, {})
        mean = analysis.mean_percent(condition)
        lines.append(f"{condition} viewing: {len(people)} participants, mean {_number(mean, 0)}%")
        lines.extend(f"  {printable(p):<20} {percent:5.1f}%" for p, percent in people.items())
    lines += ["", "stimulus  " + "  ".join(f"{c:>12}" for c in CONDITIONS)]
    for stimulus, by_condition in sorted(analysis.counts.items()):
        cells = []
        for condition in CONDITIONS:
            hit, total = by_condition.get(condition, (0, 0))
            cells.append(f"{f'{hit}/{total}':>12}")
        lines.append(f"{printable(stimulus):<8}  " + "  ".join(cells))
    welch = analysis.welch
    lines.append("")
    if welch is None:
        lines.append("Welch t-test: needs two participants in each condition, not all alike")
    else:
        t, df, p = _number(welch.t, 3), _number(welch.df, 2), _number(welch.p, 4)
        lines.append(f"Welch two-sample t-test: t = {t}, df = {df}, p = {p}")
    fisher = (
        "needs trials in each condition"
        if analysis.fisher_p is None
        else (f"p = {analysis.fisher_p:.4g}")
    )
    lines.append(f"Fisher's exact test (trials): {fisher}")
    return "\n".join(lines)
