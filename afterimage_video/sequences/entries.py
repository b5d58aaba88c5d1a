"""A preset's target tables ([[targets]] entries) to target specs, every key checked.

Each entry names one kind (text, svg, image, grid or pattern) and that kind's own
keys; files are found relative to the preset's folder. What a spec then becomes is
the shapes' business (:func:`afterimage_video.shapes.target.target_grid`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from afterimage_video.errors import ShapeError
from afterimage_video.limits import DEFAULT_LETTER_HEIGHT, letter_height_problem
from afterimage_video.shapes.fit import Offset
from afterimage_video.shapes.grids.asciigrid import LegendValue, legend_value
from afterimage_video.shapes.grids.patterns import (
    DIRECTIONS,
    PATTERNS,
    is_direction,
    is_pattern_kind,
)
from afterimage_video.shapes.target import (
    GridTarget,
    ImageTarget,
    PatternTarget,
    SvgTarget,
    SymbolTarget,
    TargetSpec,
    TextTarget,
    checked_thresholds,
)

SHAPE_KEYS = ("text", "svg", "image", "grid", "pattern")
ENTRY_KEYS = {
    "text": frozenset({"text", "font", "letter_height", "level", "background", "offset"}),
    "svg": frozenset({"svg", "fit", "offset", "level", "background"}),
    "image": frozenset({"image", "fit", "offset", "thresholds", "background"}),
    "grid": frozenset({"grid", "legend", "offset", "background"}),
    "pattern": frozenset(
        {
            "pattern",
            "period",
            "direction",
            "levels",
            "level",
            "colours",
            "colour",
            "symbol",
            "fit",
            "offset",
        }
    ),
}
KIND_NAMES = {
    "text": "a text",
    "svg": "an SVG",
    "image": "an image",
    "grid": "an ASCII grid",
    "pattern": "a pattern",
}
IMAGE_SUFFIXES = frozenset({".png", ".jpg", ".jpeg", ".gif", ".bmp", ".tif", ".tiff", ".webp"})


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _entry_kind(entry: Mapping[str, Any], where: str) -> str:
    kinds = [key for key in SHAPE_KEYS if key in entry]
    if not kinds:
        message = f"{where}: a target needs one shape key: {', '.join(map(repr, SHAPE_KEYS))}"
        raise ShapeError(message)
    if len(kinds) > 1:
        message = f"{where}: a target has one shape key, this one has {kinds[0]!r} and {kinds[1]!r}"
        raise ShapeError(message)
    kind = kinds[0]
    unknown = sorted(set(entry) - ENTRY_KEYS[kind])
    if unknown:
        known = ", ".join(sorted(ENTRY_KEYS[kind]))
        message = (
            f"{where}: unknown key {unknown[0]!r} for {KIND_NAMES[kind]} target; known: {known}"
        )
        raise ShapeError(message)
    return kind


def _string(entry: Mapping[str, Any], key: str, where: str) -> str:
    value = entry[key]
    if not isinstance(value, str) or not value:
        message = f"{where}: {key!r} must be a non-empty string, not {value!r}"
        raise ShapeError(message)
    return value


def _file(entry: Mapping[str, Any], key: str, where: str, base: Path) -> Path:
    return base / _string(entry, key, where)


def _optional_int(entry: Mapping[str, Any], key: str, where: str) -> int | None:
    value = entry.get(key)
    if value is not None and not _is_int(value):
        message = f"{where}: {key!r} must be a whole number (a level rank), not {value!r}"
        raise ShapeError(message)
    return value


def _positive_int(entry: Mapping[str, Any], key: str, where: str, default: int) -> int:
    value = entry.get(key, default)
    if not _is_int(value) or value < 1:
        message = f"{where}: {key!r} must be a whole number of cells >= 1, not {value!r}"
        raise ShapeError(message)
    return int(value)


def _letter_height(entry: Mapping[str, Any], where: str) -> float:
    value = entry.get("letter_height", DEFAULT_LETTER_HEIGHT)
    number_like = isinstance(value, int | float) and not isinstance(value, bool)
    # An int is finite whatever its digits (math.isfinite(10**400) would overflow).
    finite = isinstance(value, int) or (number_like and math.isfinite(value))
    if not number_like or not finite or value <= 0:
        message = f"{where}: 'letter_height' must be a positive number of cells, not {value!r}"
        raise ShapeError(message)
    problem = letter_height_problem(value)
    if problem is not None:  # too large for any grid, or for a float
        message = f"{where}: 'letter_height': {problem}"
        raise ShapeError(message)
    return float(value)


def _fit(entry: Mapping[str, Any], where: str) -> int | None:
    value = entry.get("fit", "cells")
    if value in ("cells", "grid"):
        return None
    if not _is_int(value) or value < 1:
        message = f"{where}: 'fit' must be \"cells\" or a whole number of cells >= 1, not {value!r}"
        raise ShapeError(message)
    return int(value)


def _offset(entry: Mapping[str, Any], where: str) -> Offset:
    value = entry.get("offset", [0, 0])
    if not isinstance(value, list) or len(value) != 2 or not all(map(_is_int, value)):
        message = f"{where}: 'offset' must be [columns, rows], two whole numbers, not {value!r}"
        raise ShapeError(message)
    return int(value[0]), int(value[1])


def _thresholds(entry: Mapping[str, Any], where: str) -> tuple[float, ...] | None:
    value = entry.get("thresholds")
    if value is None:
        return None
    numbers = isinstance(value, list) and all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    )
    if not numbers or not value:
        message = f"{where}: 'thresholds' must be a list of lightness values in [0, 1]"
        message += f", not {value!r}"
        raise ShapeError(message)
    return checked_thresholds([float(v) for v in value], f"{where}: 'thresholds'")


def _legend(entry: Mapping[str, Any], where: str) -> tuple[tuple[str, LegendValue], ...] | None:
    value = entry.get("legend")
    if value is None:
        return None
    if not isinstance(value, dict) or not value:
        message = (
            f'{where}: \'legend\' must be a table such as {{"#" = 2, r = "#ff0000",'
            ' "." = "background"}'
        )
        raise ShapeError(message)
    pairs: list[tuple[str, LegendValue]] = []
    for character, rank in value.items():
        if len(character) != 1 or character in "\t\r\n":
            message = f"{where}: legend key {character!r} must be one character (not a tab)"
            raise ShapeError(message)
        pairs.append((character, legend_value(rank, character, where)))
    return tuple(sorted(pairs))


def _text_entry(entry: Mapping[str, Any], where: str, base: Path) -> TextTarget:
    word = entry["text"]
    if not isinstance(word, str):
        message = f"{where}: 'text' must be a string, not {word!r}"
        raise ShapeError(message)
    font = entry.get("font")
    return TextTarget(
        word=word,
        font=None if font is None else _file(entry, "font", where, base),
        letter_height=_letter_height(entry, where),
        level=_optional_int(entry, "level", where),
        background=_optional_int(entry, "background", where),
        offset=_offset(entry, where),
    )


def _svg_entry(entry: Mapping[str, Any], where: str, base: Path) -> SvgTarget:
    return SvgTarget(
        path=_file(entry, "svg", where, base),
        fit=_fit(entry, where),
        offset=_offset(entry, where),
        level=_optional_int(entry, "level", where),
        background=_optional_int(entry, "background", where),
    )


def _image_entry(entry: Mapping[str, Any], where: str, base: Path) -> ImageTarget:
    return ImageTarget(
        path=_file(entry, "image", where, base),
        fit=_fit(entry, where),
        offset=_offset(entry, where),
        thresholds=_thresholds(entry, where),
        background=_optional_int(entry, "background", where),
    )


def _grid_entry(entry: Mapping[str, Any], where: str, base: Path) -> GridTarget:
    return GridTarget(
        path=_file(entry, "grid", where, base),
        legend=_legend(entry, where),
        offset=_offset(entry, where),
        background=_optional_int(entry, "background", where),
    )


def _symbol(entry: Mapping[str, Any], where: str, base: Path) -> SymbolTarget | None:
    """A pattern's symbol: a file name (with the pattern's fit and offset) or a target table."""
    value = entry.get("symbol")
    placement_keys = [key for key in ("fit", "offset") if key in entry]
    if value is None:
        if placement_keys:
            message = f"{where}: {placement_keys[0]!r} places a symbol, and this pattern has none"
            raise ShapeError(message)
        return None
    if isinstance(value, dict):
        if placement_keys:
            message = f"{where}: give {placement_keys[0]!r} inside the symbol table"
            raise ShapeError(message)
        symbol = target_from_entry(value, f"{where}: symbol", base)
        if isinstance(symbol, PatternTarget):
            message = f"{where}: a symbol cannot itself be a pattern"
            raise ShapeError(message)
        return symbol
    name = _string(entry, "symbol", where)
    suffix = Path(name).suffix.lower()
    if suffix == ".svg":
        return SvgTarget(base / name, fit=_fit(entry, where), offset=_offset(entry, where))
    if suffix in IMAGE_SUFFIXES:
        return ImageTarget(base / name, fit=_fit(entry, where), offset=_offset(entry, where))
    if suffix == ".txt":
        if "fit" in entry:
            message = f"{where}: an ASCII grid symbol is not scaled: drop 'fit'"
            raise ShapeError(message)
        return GridTarget(base / name, offset=_offset(entry, where))
    message = (
        f"{where}: symbol {name!r} must be an .svg, image or .txt grid file, or a table"
        ' such as {text = "A"}'
    )
    raise ShapeError(message)


def _levels(entry: Mapping[str, Any], where: str, kind: str) -> tuple[int, ...] | None:
    if "level" in entry:
        if kind != "solid" or "levels" in entry:
            message = f"{where}: 'level' is for a solid pattern; a {kind} pattern takes 'levels'"
            raise ShapeError(message)
        level = _optional_int(entry, "level", where)
        return None if level is None else (level,)
    value = entry.get("levels")
    if value is None:
        return None
    if not isinstance(value, list) or not value or not all(map(_is_int, value)):
        message = f"{where}: 'levels' must be a list of level ranks such as [1, 2], not {value!r}"
        raise ShapeError(message)
    return tuple(int(v) for v in value)


def _colours(entry: Mapping[str, Any], where: str, kind: str) -> tuple[str, ...] | None:
    """A pattern's colours instead of its levels: 'colours' (a list), or 'colour' (solid)."""
    from afterimage_video.shapes.svg.csscolour import css_colour

    given = [key for key in ("level", "levels", "colour", "colours") if key in entry]
    if len(given) > 1:
        message = f"{where}: give one of {given[0]!r} and {given[1]!r}, not both"
        raise ShapeError(message)
    if "colour" in entry:
        if kind != "solid":
            message = f"{where}: 'colour' is for a solid pattern; a {kind} pattern takes 'colours'"
            raise ShapeError(message)
        value: Any = [entry["colour"]]
    else:
        value = entry.get("colours")
        if value is None:
            return None
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
        message = (
            f"{where}: 'colours' must be a list of CSS colours such as"
            f' ["#ff0000", "#00ffff"], not {value!r}'
        )
        raise ShapeError(message)
    key = "colour" if "colour" in entry else "colours"
    for colour in value:
        css_colour(colour, f"{where}: {key!r}")
    return tuple(value)


def _pattern_entry(entry: Mapping[str, Any], where: str, base: Path) -> PatternTarget:
    kind = _string(entry, "pattern", where)
    if not is_pattern_kind(kind):
        message = f"{where}: unknown pattern {kind!r}; use one of {', '.join(PATTERNS)}"
        raise ShapeError(message)
    direction = entry.get("direction", "vertical")
    if not is_direction(direction) or ("direction" in entry and kind != "stripes"):
        message = f"{where}: 'direction' is {', '.join(DIRECTIONS)}, for stripes only"
        raise ShapeError(message)
    return PatternTarget(
        kind=kind,
        period=_positive_int(entry, "period", where, 1),
        direction=direction,
        levels=_levels(entry, where, kind),
        colours=_colours(entry, where, kind),
        symbol=_symbol(entry, where, base),
    )


ENTRY_READERS = {
    "text": _text_entry,
    "svg": _svg_entry,
    "image": _image_entry,
    "grid": _grid_entry,
    "pattern": _pattern_entry,
}


def target_from_entry(entry: dict[str, Any], where: str, base: Path) -> TargetSpec:
    """One target from a preset table such as ``{text = "hello", level = 2}``.

    The table has one shape key (text, svg, image, grid or pattern) and that
    kind's options. `where` names the file and entry in error messages;
    relative file names (fonts, drawings) are taken relative to `base`, the
    preset's folder.
    """
    if not isinstance(entry, dict):
        message = f'{where}: a target must be a table such as {{text = "hello"}}, not {entry!r}'
        raise ShapeError(message)
    kind = _entry_kind(entry, where)
    reader: Any = ENTRY_READERS[kind]
    spec: TargetSpec = reader(entry, where, base)
    return spec
