"""Presets: a sequence described in a TOML file, and the paper's own sequences shipped as presets.

A preset names its targets (a list of tables, each handed to
:func:`afterimage_video.target.target_from_entry`), its rule set (f1..f6 or a
rule-set file beside the preset), seed, sizes, timing and format::

    title = "Video Example VII: rule set f6"
    rules = "f6"
    seed = 7
    targets = [{ text = "hello" }]
    bias_seconds = 20
    trigger_seconds = 5

Every key but ``title`` and ``targets`` is optional; command-line options
override the preset's values (see :func:`overlay`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, fields
from decimal import Decimal
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any

from .errors import InputError
from .export import VideoRequest
from .grid import Geometry, parse_size
from .mp4 import DEFAULT_CRF, Mp4Options
from .pipeline import DEFAULT_BLUR, DEFAULT_SEED, RenderSettings
from .rules import BUILTIN_RULE_SETS, RuleSet, load_rule_set_file
from .sourcefile import read_toml
from .target import TargetSpec, target_from_entry
from .timeline import DEFAULT_FPS, Timing

DEFAULT_SQUARE = 25
DEFAULT_SIZE = (800, 600)
FORMATS = ("mp4", "gif")


@dataclass(frozen=True)
class SequenceOptions:
    """Everything a preset or the command line can set; None means not set here."""

    targets: tuple[TargetSpec, ...] | None = None
    rules: RuleSet | None = None
    seed: int | None = None
    size: tuple[int, int] | None = None
    square: int | None = None
    blur: int | None = None
    fps: int | None = None
    bias_seconds: Fraction | None = None
    trigger_seconds: tuple[Fraction, ...] | None = None
    order: str | None = None
    format: str | None = None
    profile: str | None = None
    crf: float | None = None
    loop: int | None = None


def overlay(base: SequenceOptions, top: SequenceOptions) -> SequenceOptions:
    """`top`'s values where it has them, `base`'s elsewhere."""
    chosen = {
        f.name: getattr(top, f.name) if getattr(top, f.name) is not None else getattr(base, f.name)
        for f in fields(SequenceOptions)
    }
    return SequenceOptions(**chosen)


def _default(value: int | None, default: int) -> int:
    return default if value is None else value


def render_settings(options: SequenceOptions) -> RenderSettings:
    if not options.targets:
        message = (
            "no target given: use --text WORD, --svg FILE, --image FILE, --grid FILE or"
            " --pattern SPEC (two or more make a multi-trigger sequence)"
        )
        raise InputError(message)
    width, height = options.size or DEFAULT_SIZE
    return RenderSettings(
        targets=options.targets,
        rules=options.rules or BUILTIN_RULE_SETS["f6"],
        seed=DEFAULT_SEED if options.seed is None else options.seed,
        geometry=Geometry(width, height, _default(options.square, DEFAULT_SQUARE)),
        blur=DEFAULT_BLUR if options.blur is None else options.blur,
    )


def video_request(
    options: SequenceOptions, output: Path | None, stills: Path | None
) -> VideoRequest:
    timing = Timing(
        fps=_default(options.fps, DEFAULT_FPS),
        bias_seconds=options.bias_seconds,
        trigger_seconds=options.trigger_seconds,
        order=options.order or "afterimage",
    )
    mp4 = Mp4Options(
        profile=options.profile or "browser",
        crf=DEFAULT_CRF if options.crf is None else options.crf,
    )
    return VideoRequest(output=output, stills=stills, timing=timing, mp4=mp4, loop=options.loop)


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


def _fail(path: Path, key: str, what: str) -> InputError:
    return InputError(f"{path}: key {key!r}: {what}")


def _int(document: dict[str, Any], key: str, path: Path) -> int | None:
    value = document.get(key)
    if value is not None and (isinstance(value, bool) or not isinstance(value, int)):
        raise _fail(path, key, f"{value!r} is not a whole number")
    return value


def _seconds(value: Any, path: Path, key: str) -> Fraction:
    if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
        raise _fail(path, key, f"{value!r} is not a positive number of seconds")
    return Fraction(Decimal(str(value)))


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
            return parse_size(value)
        except InputError as error:
            raise _fail(path, "size", str(error)) from None
    if (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int) and not isinstance(v, bool) for v in value)
    ):
        return value[0], value[1]
    raise _fail(path, "size", f"{value!r} is neither 'WxH' nor [width, height]")


def _rules(value: Any, path: Path) -> tuple[RuleSet | None, Path | None]:
    if value is None:
        return None, None
    if not isinstance(value, str):
        raise _fail(path, "rules", f"{value!r} is neither f1..f6 nor a rule-set file name")
    if value in BUILTIN_RULE_SETS:
        return BUILTIN_RULE_SETS[value], None
    file = path.parent / value
    return load_rule_set_file(file), file


def _targets(value: Any, path: Path) -> tuple[TargetSpec, ...]:
    if not isinstance(value, list) or not value or not all(isinstance(v, dict) for v in value):
        raise _fail(path, "targets", 'give a list of target tables, e.g. [{ text = "hello" }]')
    return tuple(
        target_from_entry(entry, f"{path}: targets[{index}]", path.parent)
        for index, entry in enumerate(value, 1)
    )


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
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _fail(path, "crf", f"{value!r} is not a number")
    return float(value)


def read_document(path: Path) -> dict[str, Any]:
    return read_toml(path, "preset", InputError)


def preset_title(path: Path) -> str:
    """The preset's one-line title, read without building its targets."""
    title = read_document(path).get("title")
    if not isinstance(title, str) or not title.strip():
        raise _fail(path, "title", "give a one-line title (a string)")
    return " ".join(title.split())


def load_preset(path: Path) -> Preset:
    document = read_document(path)
    unknown = sorted(set(document) - _KEYS)
    if unknown:
        known = ", ".join(sorted(_KEYS))
        raise _fail(path, unknown[0], f"unknown key; a preset has {known}")
    title = preset_title(path)
    rules, rules_file = _rules(document.get("rules"), path)
    bias = document.get("bias_seconds")
    options = SequenceOptions(
        targets=_targets(document.get("targets"), path),
        rules=rules,
        seed=_int(document, "seed", path),
        size=_size(document.get("size"), path),
        square=_int(document, "square", path),
        blur=_int(document, "blur", path),
        fps=_int(document, "fps", path),
        bias_seconds=None if bias is None else _seconds(bias, path, "bias_seconds"),
        trigger_seconds=_trigger_seconds(document.get("trigger_seconds"), path),
        order=_choice(document, "order", path, ("afterimage", "normal")),
        format=_choice(document, "format", path, FORMATS),
        profile=_choice(document, "profile", path, ("browser", "exact")),
        crf=_crf(document.get("crf"), path),
        loop=_int(document, "loop", path),
    )
    return Preset(path.stem, path, title, options, rules_file, document)


def packaged_presets_dir() -> Path:
    """The presets shipped with the package (the repository's presets/ folder)."""
    return Path(str(resources.files("afterimage_video.shipped_presets")))


def preset_files(directory: Path) -> list[Path]:
    """The presets in a folder; the files they use (rule sets, drawings) live in subfolders."""
    if not directory.is_dir():
        message = f"{directory}: not a folder of presets"
        raise InputError(message)
    return sorted(directory.glob("*.toml"), key=lambda p: p.name)


def find_preset(name_or_path: str) -> Path:
    """A preset file by path, or a packaged preset by name (with or without .toml)."""
    path = Path(name_or_path)
    if path.is_file():
        return path
    packaged = packaged_presets_dir() / (path.stem + ".toml")
    if path.parent == Path() and packaged.is_file():
        return packaged
    message = (
        f"{name_or_path}: no such preset file or packaged preset"
        " (afterimage-video presets list shows them)"
    )
    raise InputError(message)
