"""Display profiles: one screen's viewing geometry, its gamma, and the rule sets tuned on it.

The paper tuned its greys on one display and says that on another "the
solution would be to repeat construction as described, but using the specific
display in question" (Section 2). A profile is what such a construction
leaves: a TOML file, written by the calibration page or by hand::

    name = "my-projector"
    description = "the hall's projector, 3 m wide"
    dpi = 14.5                 # pixels per inch as shown
    distance_cm = 600          # viewing distance
    gamma = 2.2                # light = (grey / 255) ** gamma
    date = "2026-12-17"
    notes = "lights off"

    [rules.f2]                 # f2 as tuned on this display (any of f1..f6)
    name = "f2-my-projector"
    pairs = [[0, 0, 1], [1, 1, 2], [0, 0.85, 2], [1, 0.17, 1]]

    [primaries.red.rules.f6]   # f6 as tuned on the red primary alone (calibrate --channels
    name = "f6-red-mine"       # rgb): a colour render's red channel in the rgb basis
    pairs = [[1, 0.52, 1], [0, 0.3, 1], [0, 0.48, 2], [1, 0.7, 2]]

    [model]                    # the afterimage model fitted to this display (model fit)
    k = 0.35

A tuned rule set may also be a file beside the profile: ``rules.f2 =
"f2-mine.toml"``. `render --display` takes the profile's dpi and distance as
``--viewing`` and uses its tuned version of the rule set in effect; a colour render in the
rgb basis uses a primary's own tuning for that primary's channel where the profile has one
(else the profile's one tuning, else the paper's). Only
``dpi`` is required; the rest default to the paper's 60 cm and sRGB's gamma.
"""

from __future__ import annotations

import datetime
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError, RuleSetError
from afterimage_video.rendering.viewing import PAPER_DISTANCE_CM, Viewing, viewing_problem
from afterimage_video.rules.ruleset import (
    BUILTIN_RULE_SETS,
    RuleSet,
    load_rule_set_file,
    rule_set_from_triples,
)
from afterimage_video.sourcefile import read_toml, stands_at

SRGB_GAMMA = 2.2  # sRGB's nominal gamma: what a display is taken to have until measured
GAMMA_RANGE = (1.0, 4.0)  # displays measure about 1.8..2.6; outside this is a typo
KEYS = (
    "name", "description", "dpi", "distance_cm", "gamma", "date", "notes", "rules", "primaries",
    "model",
)  # fmt: skip
PRIMARIES = ("red", "green", "blue")  # the channels of the rgb basis, in order


@dataclass(frozen=True)
class DisplayProfile:
    """A display as calibrated: geometry, gamma, and the paper's rule sets tuned on it."""

    name: str
    viewing: Viewing
    gamma: float = SRGB_GAMMA
    description: str = ""
    date: str = ""
    notes: str = ""
    # paper rule-set name (f1..f6) -> that rule set's intensities tuned on this display
    rules: Mapping[str, RuleSet] = field(default_factory=dict)
    # primary (red, green, blue) -> paper rule-set name -> tuned on that primary alone
    primaries: Mapping[str, Mapping[str, RuleSet]] = field(default_factory=dict)
    # the afterimage model's parameters fitted on this display (perception); numbers only
    model: Mapping[str, float] = field(default_factory=dict)

    def tuned(self, name: str) -> RuleSet | None:
        """This display's version of the paper's rule set `name`, if it was tuned here."""
        return self.rules.get(name)

    def tuned_on(self, primary: str, name: str) -> RuleSet | None:
        """The paper's rule set `name` as tuned on `primary` alone, if it was."""
        return self.primaries.get(primary, {}).get(name)


def shipped_displays_dir() -> Path:
    """The profiles shipped with the package: the paper's two displays."""
    return Path(str(resources.files("afterimage_video.rendering") / "displays"))


def shipped_display_files() -> list[Path]:
    return sorted(shipped_displays_dir().glob("*.toml"), key=lambda path: path.name)


def find_display(name_or_path: str) -> Path:
    """A profile file by path, or a shipped profile by name (with or without .toml); whatever
    stands at the path (a FIFO, a folder) goes to the reader, which says what it is."""
    path = Path(name_or_path)
    if name_or_path and stands_at(path):
        return path
    shipped = shipped_displays_dir() / (path.stem + ".toml")
    if path.parent == Path() and name_or_path and shipped.is_file():
        return shipped
    if name_or_path and path.is_dir():
        return path
    names = ", ".join(path.stem for path in shipped_display_files())
    message = (
        f"{name_or_path}: no such display profile file or shipped profile"
        f" (shipped: {names}; afterimage-video displays list shows them)"
    )
    raise InputError(message)


def load_display(path: Path) -> DisplayProfile:
    """Read and check a display profile; errors name the file and key."""
    document = read_toml(path, "display profile", InputError)
    return display_from_document(document, str(path), path.parent, path.stem)


def display_from_document(
    document: Mapping[str, Any], where: str, folder: Path, default_name: str
) -> DisplayProfile:
    """A profile from a parsed document; `folder` is where its rule-set files are found."""
    unknown = sorted(set(document) - set(KEYS))
    if unknown:
        message = f"{where}: unknown key {unknown[0]!r}; a display profile has {', '.join(KEYS)}"
        raise InputError(message)
    if "dpi" not in document:
        message = f"{where}: missing key 'dpi', the display's pixels per inch as shown"
        raise InputError(message)
    dpi = _positive(document["dpi"], where, "dpi")
    distance = _positive(document.get("distance_cm", PAPER_DISTANCE_CM), where, "distance_cm")
    problem = viewing_problem(dpi, distance)
    if problem is not None:
        message = f"{where}: keys 'dpi' and 'distance_cm': {problem}"
        raise InputError(message)
    return DisplayProfile(
        name=_text(document, "name", where) or default_name,
        viewing=Viewing(dpi, distance),
        gamma=_gamma(document.get("gamma", SRGB_GAMMA), where),
        description=_text(document, "description", where),
        date=_date(document.get("date", ""), where),
        notes=_text(document, "notes", where),
        rules=_tuned_rules(document.get("rules", {}), where, folder),
        primaries=_primaries(document.get("primaries", {}), where, folder),
        model=_model(document.get("model", {}), where),
    )


def _fail(where: str, key: str, problem: str) -> InputError:
    return InputError(f"{where}: key {key!r}: {problem}")


def _positive(value: Any, where: str, key: str) -> Fraction:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(where, key, f"{value!r} is not a number")
    if isinstance(value, float) and not math.isfinite(value):
        raise _fail(where, key, f"{value!r} is not a finite number")
    if value <= 0:
        raise _fail(where, key, f"{value!r} must be more than 0")
    return Fraction(Decimal(str(value)))  # 113.5 as written, not as a binary float


def _text(document: Mapping[str, Any], key: str, where: str) -> str:
    value = document.get(key, "")
    if not isinstance(value, str):
        raise _fail(where, key, f"{value!r} is not a string")
    return value


def _gamma(value: Any, where: str) -> float:
    low, high = GAMMA_RANGE
    if isinstance(value, bool) or not isinstance(value, int | float) or not low <= value <= high:
        raise _fail(where, "gamma", f"{value!r} must be a number from {low:g} to {high:g}")
    return float(value)


def _date(value: Any, where: str) -> str:
    """A TOML date (2026-12-17), date-time or a string, kept as ISO text."""
    if isinstance(value, datetime.date | datetime.datetime):
        return value.isoformat()
    if not isinstance(value, str):
        raise _fail(where, "date", f"{value!r} is neither a date nor a string")
    return value


def _model(value: Any, where: str) -> dict[str, float]:
    if not isinstance(value, dict):
        raise _fail(where, "model", "give a table of the model's parameters, e.g. [model] k = 0.4")
    for key, number in value.items():
        finite = isinstance(number, int | float) and math.isfinite(number)
        if isinstance(number, bool) or not finite:
            raise _fail(where, f"model.{key}", f"{number!r} is not a finite number")
    return {key: float(number) for key, number in value.items()}


def _primaries(value: Any, where: str, folder: Path) -> dict[str, dict[str, RuleSet]]:
    """[primaries.red.rules.f6] ...: each primary's own tunings, as [rules] holds them."""
    example = "e.g. [primaries.red.rules.f6]"
    if not isinstance(value, dict):
        raise _fail(where, "primaries", f"give a table of the primaries' tunings, {example}")
    tuned = {}
    for primary, entry in value.items():
        key = f"primaries.{primary}"
        if primary not in PRIMARIES:
            raise _fail(where, key, f"name a primary: {', '.join(PRIMARIES)}")
        if not isinstance(entry, dict) or set(entry) - {"rules"}:
            raise _fail(where, key, f"give its tuned rule sets as [{key}.rules.f6]")
        tuned[primary] = _tuned_rules(entry.get("rules", {}), where, folder, f"{key}.rules")
    return tuned


def _tuned_rules(value: Any, where: str, folder: Path, table: str = "rules") -> dict[str, RuleSet]:
    if not isinstance(value, dict):
        message = f"give a table of tuned rule sets by the paper's names, e.g. [{table}.f2]"
        raise _fail(where, table, message)
    tuned = {}
    for paper_name, entry in value.items():
        key = f"{table}.{paper_name}"
        if paper_name not in BUILTIN_RULE_SETS:
            known = ", ".join(BUILTIN_RULE_SETS)
            raise _fail(where, key, f"name the paper's rule set this tunes: one of {known}")
        rules = _tuned_entry(entry, f"{where}: key {key!r}", folder, paper_name)
        _check_same_structure(rules, BUILTIN_RULE_SETS[paper_name], f"{where}: key {key!r}")
        tuned[paper_name] = rules
    return tuned


def _tuned_entry(entry: Any, where: str, folder: Path, paper_name: str) -> RuleSet:
    if isinstance(entry, str):
        try:
            return load_rule_set_file(folder / entry)
        except RuleSetError as error:
            message = f"{where}: {error}"
            raise RuleSetError(message) from None
    if not isinstance(entry, dict):
        message = f"{where}: give a table (name, pairs) or a rule-set file name"
        raise RuleSetError(message)
    unknown = sorted(set(entry) - {"name", "pairs"})
    if unknown:
        message = f"{where}: unknown key {unknown[0]!r}; a tuned rule set has 'name' and 'pairs'"
        raise RuleSetError(message)
    name = entry.get("name", f"{paper_name}-tuned")
    if not isinstance(name, str) or not name.isprintable() or name in BUILTIN_RULE_SETS:
        message = f"{where}: 'name' {name!r} must be one line of text, not f1..f6"
        raise RuleSetError(message)
    if "pairs" not in entry:
        message = f"{where}: missing key 'pairs' = [[bias, trigger, level], ...]"
        raise RuleSetError(message)
    return rule_set_from_triples(name, entry["pairs"], where)


def _check_same_structure(rules: RuleSet, paper: RuleSet, where: str) -> None:
    """A tuned rule set moves the paper's intensities, never its arrows: same pairs, same levels."""
    ranks = [pair.rank for pair in rules.pairs]
    paper_ranks = [pair.rank for pair in paper.pairs]
    if ranks != paper_ranks:
        message = (
            f"{where}: pairs give levels {ranks}, but {paper.name} gives {paper_ranks};"
            f" a tuned {paper.name} keeps the paper's pairs in order and changes intensities only"
        )
        raise RuleSetError(message)


def profile_lines(profile: DisplayProfile) -> list[str]:
    """`displays show`: what the profile holds, one fact a line."""
    viewing = profile.viewing
    lines = [
        f"display {profile.name}",
        *([profile.description] if profile.description else []),
        f"  viewing {viewing.text} (--viewing {viewing.text}; scale"
        f" {float(viewing.scale):.3g} of the paper's 98 dpi at 60 cm)",
        f"  gamma {profile.gamma:g}",
    ]
    if profile.date:
        lines.append(f"  calibrated {profile.date}")
    if profile.notes:
        lines.append(f"  notes: {profile.notes}")
    for paper_name, rules in profile.rules.items():
        pairs = ", ".join(f"({p.bias:g}, {p.trigger:g}) -> a{p.rank}" for p in rules.pairs)
        lines.append(f"  {paper_name} tuned as {rules.name}: {pairs}")
    for primary, tunings in profile.primaries.items():
        for paper_name, rules in tunings.items():
            pairs = ", ".join(f"({p.bias:g}, {p.trigger:g}) -> a{p.rank}" for p in rules.pairs)
            lines.append(f"  {paper_name} tuned on the {primary} primary as {rules.name}: {pairs}")
    if not profile.rules and not profile.primaries:
        lines.append("  rule sets: the paper's (none tuned on this display)")
    if profile.model:
        shown = ", ".join(f"{key} = {value:g}" for key, value in profile.model.items())
        lines.append(f"  model: {shown}")
    return lines


def profile_document(profile: DisplayProfile) -> dict[str, Any]:
    """`displays show --json`, and the form a profile is written in (TOML or JSON)."""
    viewing = profile.viewing
    document: dict[str, Any] = {"name": profile.name}
    if profile.description:
        document["description"] = profile.description
    document["dpi"] = _number(viewing.dpi)
    document["distance_cm"] = _number(viewing.distance_cm)
    document["gamma"] = profile.gamma
    for key in ("date", "notes"):
        if getattr(profile, key):
            document[key] = getattr(profile, key)
    if profile.rules:
        document["rules"] = _rules_document(profile.rules)
    if profile.primaries:
        document["primaries"] = {
            primary: {"rules": _rules_document(tunings)}
            for primary, tunings in profile.primaries.items()
        }
    if profile.model:
        document["model"] = dict(profile.model)
    return document


def _rules_document(tunings: Mapping[str, RuleSet]) -> dict[str, Any]:
    return {
        name: {"name": rules.name, "pairs": rules.as_triples()} for name, rules in tunings.items()
    }


def _number(value: Fraction) -> int | float:
    return value.numerator if value.denominator == 1 else float(value)


def profile_toml(profile: DisplayProfile) -> str:
    """The profile as a TOML file that load_display reads back (the calibration page writes
    the same form)."""
    document = profile_document(profile)
    tables = {key: document.pop(key) for key in ("rules", "primaries", "model") if key in document}
    lines = [f"{key} = {_toml_value(value)}" for key, value in document.items()]
    tuned = [(f"rules.{name}", rules) for name, rules in tables.get("rules", {}).items()]
    for primary, entry in tables.get("primaries", {}).items():
        tuned += [(f"primaries.{primary}.rules.{n}", r) for n, r in entry["rules"].items()]
    for table, rules in tuned:
        lines += ["", f"[{table}]", f"name = {_toml_value(rules['name'])}"]
        lines.append(_pairs_line(rules["pairs"]))
    if "model" in tables:
        lines += ["", "[model]"]
        lines += [f"{key} = {_toml_value(value)}" for key, value in tables["model"].items()]
    return "\n".join(lines) + "\n"


def rule_set_toml(rules: RuleSet) -> str:
    """A rule-set file (name and pairs), as --rules FILE and rules show read it."""
    return f"name = {_toml_value(rules.name)}\n{_pairs_line(rules.as_triples())}\n"


def _pairs_line(pairs: list[list[float | int]]) -> str:
    return "pairs = [" + ", ".join(f"[{_n(b)}, {_n(t)}, {rank}]" for b, t, rank in pairs) + "]"


def _n(value: float | int) -> str:
    return str(int(value)) if float(value).is_integer() else repr(float(value))


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if isinstance(value, bool):
        return "true" if value else "false"
    return _n(value)
