"""Presets: a sequence described in a TOML file, and the paper's own sequences shipped as presets.

A preset names its targets (a list of tables, each handed to
:func:`afterimage_video.sequences.entries.target_from_entry`), its rule set (f1..f6 or a
rule-set file beside the preset), seed, sizes, timing and format::

    title = "Video Example VII: rule set f6"
    rules = "f6"
    seed = 7
    targets = [{ text = "hello" }]
    bias_seconds = 20
    trigger_seconds = 5

Every key but ``title`` and ``targets`` is optional; command-line options
override the preset's values (see :func:`afterimage_video.sequences.options.overlay`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, fields, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from afterimage_video import limits
from afterimage_video.errors import InputError
from afterimage_video.grid import parse_size, size_problem
from afterimage_video.limits import WholeRange
from afterimage_video.output.export.clash import Input
from afterimage_video.output.export.export import target_inputs
from afterimage_video.output.export.formats import ALL_PROFILES
from afterimage_video.output.timing.framerate import toml_fps
from afterimage_video.rendering.viewing import (
    Viewing,
    viewing_value,
)
from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, RuleSet, load_rule_set_file
from afterimage_video.sequences.catalogue import (
    document_title,
    preset_error,
    read_document,
)
from afterimage_video.sequences.containment import check_inside, named_files
from afterimage_video.sequences.displays import preset_display, preset_display_file
from afterimage_video.sequences.entries import target_from_entry
from afterimage_video.sequences.options import (
    FORMATS,
    SequenceOptions,
    Sources,
    check_sequence,
    with_display,
)
from afterimage_video.shapes.target import (
    ImageTarget,
    PatternTarget,
    SvgTarget,
    TargetSpec,
    TextTarget,
)


@dataclass(frozen=True)
class Preset:
    name: str  # the file name without .toml
    path: Path
    title: str
    options: SequenceOptions
    rules_file: Path | None  # a rule-set file the preset names, for up-to-date checks
    document: dict[str, Any]  # the parsed TOML, for finding the files it names

    @property
    def format(self) -> str:
        return self.options.format or "mp4"


_KEYS = {f.name for f in fields(SequenceOptions)} | {"title", "description"}


_fail = preset_error


def _int(document: dict[str, Any], key: str, path: Path, bound: WholeRange) -> int | None:
    value = document.get(key)
    problem = None if value is None else bound.problem(value)
    if problem is not None:
        raise _fail(path, key, problem)
    return value


def _fps(value: Any, path: Path) -> Fraction | None:
    if value is None:
        return None
    fps = toml_fps(value)
    if isinstance(fps, str):
        raise _fail(path, "fps", fps)
    return fps


def _seconds(value: Any, path: Path, key: str) -> Fraction:
    seconds = limits.number_seconds(value)
    if isinstance(seconds, str):
        raise _fail(path, key, f"{value!r} {seconds}")
    return seconds


def _choice(document: dict[str, Any], key: str, path: Path, allowed: Iterable[str]) -> str | None:
    value = document.get(key)
    allowed = tuple(allowed)
    if value is not None and value not in allowed:
        raise _fail(path, key, f"{value!r} is not one of {', '.join(allowed)}")
    return value


def _size(value: Any, path: Path) -> tuple[int, int] | None:
    if value is None:
        return None
    if isinstance(value, str):
        try:
            width, height = parse_size(value)
        except InputError as error:
            raise _fail(path, "size", str(error)) from None
    elif (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        width, height = value
    else:
        raise _fail(path, "size", f"{value!r} is neither 'WxH' nor [width, height]")
    problem = size_problem(width, height)
    if problem is not None:
        raise _fail(path, "size", f"image size {problem}")
    return width, height


def _viewing(value: Any, path: Path) -> Viewing | None:
    if value is None:
        return None
    viewing = viewing_value(value)
    if isinstance(viewing, str):
        raise _fail(path, "viewing", viewing)
    return viewing


def _rules(value: Any, path: Path, allow_outside: bool) -> tuple[RuleSet | None, Path | None]:
    if value is None:
        return None, None
    if not isinstance(value, str):
        raise _fail(path, "rules", f"{value!r} is neither f1..f6 nor a rule-set file name")
    if value in BUILTIN_RULE_SETS:
        return BUILTIN_RULE_SETS[value], None
    file = path.parent / value
    if not allow_outside:
        check_inside(str(path), "rules", file, path.parent)
    if not file.is_file():  # a mistyped name or a missing file: say which key asked for it
        known = ", ".join(BUILTIN_RULE_SETS)
        raise _fail(
            path,
            "rules",
            f"{value!r} is neither one of {known} nor a rule-set file ({file}: not found)",
        )
    return load_rule_set_file(file), file


def _targets(value: Any, path: Path, allow_outside: bool) -> tuple[TargetSpec, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, dict) for v in value):
        raise _fail(path, "targets", 'give a list of target tables, e.g. [{ text = "hello" }]')
    targets = []
    for index, entry in enumerate(value, 1):
        where = f"{path}: targets[{index}]"
        spec = target_from_entry(entry, where, path.parent)
        for key, file in () if allow_outside else named_files(spec):
            check_inside(where, key, file, path.parent)
        _check_target_numbers(spec, where)
        targets.append(spec)
    return tuple(targets)


def _check_target_numbers(spec: TargetSpec, where: str) -> None:
    """The bounds of limits.py on a target table's numbers, naming the table and key."""
    problem = None
    if isinstance(spec, TextTarget):
        key, problem = "letter_height", limits.letter_height_problem(spec.letter_height)
    elif isinstance(spec, SvgTarget | ImageTarget) and spec.fit is not None:
        key, problem = "fit", replace(limits.CELLS, noun="fit").problem(spec.fit)
    elif isinstance(spec, PatternTarget):
        if spec.symbol is not None:
            _check_target_numbers(spec.symbol, f"{where}: symbol")
        key, problem = "period", replace(limits.CELLS, noun="period").problem(spec.period)
    if problem is not None:
        message = f"{where}: {key!r}: {problem}"
        raise InputError(message)


def _trigger_seconds(value: Any, path: Path) -> tuple[Fraction, ...] | None:
    if value is None:
        return None
    values = value if isinstance(value, list) else [value]
    if not values:
        raise _fail(path, "trigger_seconds", "give at least one number of seconds")
    return tuple(_seconds(v, path, "trigger_seconds") for v in values)


def _crf(value: Any, path: Path) -> float | None:
    if value is None:
        return None
    problem = limits.crf_problem(value)
    if problem is not None:
        raise _fail(path, "crf", problem)
    return float(value)


def load_preset(path: Path, allow_outside: bool = False) -> Preset:
    """The preset in `path`; the files it names must lie in its folder unless `allow_outside`
    (see containment)."""
    return preset_from_document(read_document(path), path, allow_outside)


def preset_from_document(
    document: dict[str, Any], path: Path, allow_outside: bool = False
) -> Preset:
    """The preset a parsed document describes, as if read from `path` (which names it in
    messages, and whose folder holds the files it names): what the studio and the Python
    API hand over, checked as a file would be."""
    unknown = sorted(set(document) - _KEYS)
    if unknown:
        known = ", ".join(sorted(_KEYS))
        raise _fail(path, unknown[0], f"unknown key; a preset has {known}")
    title = document_title(document, path)
    if not isinstance(document.get("description", ""), str):
        raise _fail(path, "description", "give a description as a string")
    from afterimage_video.sequences.colour import checked_basis, checked_colour, preset_rules

    channel_rules = preset_rules(
        document.get("rules"),
        lambda name: _rules(name, path, allow_outside)[0] or BUILTIN_RULE_SETS["f6"],
        f"{path}: key 'rules'",
    )
    rules, rules_file = (
        (None, None) if channel_rules else _rules(document.get("rules"), path, allow_outside)
    )
    colour_keys = {
        key: (checked_basis if key == "channels" else checked_colour)(
            document[key], f"{path}: key {key!r}"
        )
        for key in ("channels", "text_colour", "background_colour")
        if key in document
    }
    bias = document.get("bias_seconds")
    options = SequenceOptions(
        targets=_targets(document.get("targets"), path, allow_outside),
        rules=rules,
        seed=_int(document, "seed", path, limits.SEED),
        size=_size(document.get("size"), path),
        square=_int(document, "square", path, limits.SQUARE),
        blur=_int(document, "blur", path, limits.BLUR),
        fps=_fps(document.get("fps"), path),
        bias_seconds=None if bias is None else _seconds(bias, path, "bias_seconds"),
        trigger_seconds=_trigger_seconds(document.get("trigger_seconds"), path),
        order=_choice(document, "order", path, ("afterimage", "normal")),
        format=_choice(document, "format", path, FORMATS),
        profile=_choice(document, "profile", path, ALL_PROFILES),
        crf=_crf(document.get("crf"), path),
        loop=_int(document, "loop", path, limits.PLAYS),
        viewing=_viewing(document.get("viewing"), path),
        display=preset_display(document.get("display"), path, allow_outside),
        channel_rules=channel_rules,
        **colour_keys,
    )
    if options.viewing is not None and options.display is not None:
        raise _fail(path, "display", "give viewing or display, not both (the display has one)")
    preset = Preset(path.stem, path, title, options, rules_file, document)
    sources = Sources.of_preset(path, options)
    if options.display is not None:
        sources = Sources({**sources.named, "viewing": f"{path}: key 'display'"})
    check_sequence(with_display(options), preset.format, sources)
    return preset


def preset_inputs(preset: Preset) -> list[Input]:
    """Every file a render of the preset reads: the preset, the rule-set and display files it
    names, its targets' files (and the grid font), so that no output replaces one."""
    inputs: list[Input] = [("the preset", preset.path)]
    if preset.rules_file is not None:
        inputs.append(("the preset's rule set", preset.rules_file))
    # allow_outside: the preset was loaded, its display checked as the run allowed
    display = preset_display_file(preset.document.get("display"), preset.path, True)
    if display is not None:
        inputs.append(("the preset's display profile", display))
    targets = preset.options.targets or ()
    inputs += [(f"{role} the preset names", path) for role, path in target_inputs(targets)]
    return inputs
