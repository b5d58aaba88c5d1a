"""A sequence as a preset's keys: built from keyword arguments, written as a preset's TOML.

A sequence of the Python API and of the studio is a preset document, the dict that a
preset file parses to; it is checked and read by the preset reader itself
(:func:`afterimage_video.sequences.presets.preset_from_document`), so that the preset
written from it (:func:`preset_toml`) is read back by ``render`` as the same sequence.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError

DEFAULT_TITLE = "afterimage sequence"
# The keys in the order a preset file lists them (any others are refused by the reader).
KEY_ORDER = (
    "title",
    "description",
    "targets",
    "rules",
    "channels",
    "text_colour",
    "background_colour",
    "display",
    "viewing",
    "seed",
    "size",
    "square",
    "blur",
    "fps",
    "bias_seconds",
    "trigger_seconds",
    "order",
    "format",
    "profile",
    "crf",
    "loop",
)
BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
TARGET_KINDS = ("text", "svg", "image", "grid", "pattern")
# Keyword arguments that are keys of each text target, not of the sequence.
TEXT_KEYS = ("font", "letter_height")


def _as_list(value: Any) -> list[Any]:
    return list(value) if isinstance(value, list | tuple) else [value]


def _file_name(value: Any) -> Any:
    return str(value) if isinstance(value, Path) else value


def _targets(arguments: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The targets named by text=, svg=, image=, grid=, pattern= (each a value or a list of
    them, in that order) or given whole as targets=[{...}, ...]."""
    targets = [dict(entry) for entry in arguments.get("targets") or ()]
    for kind in TARGET_KINDS:
        for value in _as_list(arguments.get(kind)) if arguments.get(kind) is not None else ():
            targets.append({kind: _file_name(value)})
    text_settings = {key: arguments[key] for key in TEXT_KEYS if arguments.get(key) is not None}
    for entry in targets:
        if "text" in entry:
            for key, value in text_settings.items():
                entry.setdefault(key, _file_name(value))
    return targets


def _size(value: Any) -> Any:
    if isinstance(value, tuple):
        return list(value)
    return value


def sequence_document(arguments: Mapping[str, Any]) -> dict[str, Any]:
    """The preset document that `sequence(**arguments)` describes; None stands for not given.

    >>> sequence_document({"text": "hello", "rules": "f6", "seed": 1})["targets"]
    [{'text': 'hello'}]
    """
    known = {*KEY_ORDER, *TARGET_KINDS, *TEXT_KEYS}
    unknown = sorted(set(arguments) - known)
    if unknown:
        message = (
            f"sequence(): unknown argument {unknown[0]!r}; it takes the preset keys"
            f" ({', '.join(KEY_ORDER)}), the targets ({', '.join(TARGET_KINDS)}) and, for"
            " words, font and letter_height"
        )
        raise InputError(message)
    document: dict[str, Any] = {"title": arguments.get("title") or DEFAULT_TITLE}
    targets = _targets(arguments)
    if targets:
        document["targets"] = targets
    for key in KEY_ORDER:
        value = arguments.get(key)
        if key in ("title", "targets") or value is None:
            continue
        if key == "size":
            value = _size(value)
        if key == "trigger_seconds" and isinstance(value, tuple):
            value = list(value)
        document[key] = _file_name(value)
    return document


def ordered(document: Mapping[str, Any]) -> dict[str, Any]:
    """The document's keys in the order of KEY_ORDER (unknown ones last, for the reader to
    refuse by name)."""
    rank = {key: index for index, key in enumerate(KEY_ORDER)}
    return {key: document[key] for key in sorted(document, key=lambda k: rank.get(k, len(rank)))}


def toml_string(text: str) -> str:
    """A TOML basic string: JSON's escapes, which TOML shares, and DEL escaped too (TOML
    forbids it raw; JSON leaves it)."""
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def toml_key(key: str) -> str:
    """A key as TOML writes it: bare where it may be (text, letter_height), else quoted."""
    return key if BARE_KEY.fullmatch(key) else toml_string(key)


def toml_value(value: Any, where: str) -> str:
    """One value of a preset as TOML: strings, whole numbers, finite numbers, booleans,
    lists and inline tables (targets, legends)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str | Path):
        return toml_string(str(value))
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            message = f"{where}: {value!r} is not a number a preset can hold"
            raise InputError(message)
        return repr(value)
    if isinstance(value, Mapping):
        items = (f"{toml_key(str(k))} = {toml_value(v, where)}" for k, v in value.items())
        return "{ " + ", ".join(items) + " }" if value else "{}"
    if isinstance(value, Sequence):
        return "[" + ", ".join(toml_value(item, where) for item in value) + "]"
    message = f"{where}: {value!r} is not a value a preset can hold (text, number, list, table)"
    raise InputError(message)


def preset_toml(document: Mapping[str, Any]) -> str:
    """The document as a preset file; targets one table a line."""
    lines = []
    for key, value in ordered(document).items():
        if key == "targets" and isinstance(value, list) and value:
            tables = ",\n".join(f"  {toml_value(entry, 'targets')}" for entry in value)
            lines.append(f"targets = [\n{tables},\n]")
        else:
            lines.append(f"{key} = {toml_value(value, key)}")
    return "\n".join(lines) + "\n"


def parsed(document: Mapping[str, Any]) -> dict[str, Any]:
    """The document as the preset file written from it parses: what is rendered is what an
    exported preset holds, to the last digit."""
    import tomllib

    return tomllib.loads(preset_toml(document))
