"""The render command's target options: which shapes, in which order, at which levels.

Every ``--text``/``--svg``/``--image``/``--grid``/``--pattern`` is one target,
collected in command-line order into ``args.targets`` as (kind, value) pairs.
The settings options (``--font``, ``--letter-height``, ``--offset``,
``--text-level``, ``--background-level``, ``--fit``, ``--thresholds``) apply to
every target of the kinds they name: the command line's own targets or, when
it gives none, a preset's, whose values they override. A pattern's symbol (in a
preset) counts as a target of its own kind, but for --background-level: a
symbol's background is the pattern. A setting given where no target is of its
kinds would change nothing, so it is refused.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from afterimage_video.errors import InputError, ShapeError
from afterimage_video.limits import LONGEST_WHOLE, MAX_SIDE, letter_height_problem
from afterimage_video.shapes.grids.patterns import (
    PATTERNS,
    Direction,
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

TARGET_OPTIONS = (
    ("--text", "text", "WORD", "a word"),
    ("--svg", "svg", "FILE", "an SVG drawing; fill greys/colours pick levels by lightness"),
    ("--image", "image", "FILE", "a bitmap (PNG, JPEG, ...); greys quantised to the levels"),
    ("--grid", "grid", "FILE", "an ASCII grid: digits 1-9 or the file's 'legend:' lines"),
    (
        "--pattern",
        "pattern",
        "SPEC",
        "checkerboard[:PERIOD], stripes[:PERIOD][:vertical|horizontal] or solid:LEVEL;"
        " add :A/B to choose the levels, e.g. checkerboard:2:1/3, or CSS colours,"
        " e.g. checkerboard:2:red/cyan (solid:red)",
    ),
)


class TargetAction(argparse.Action):
    """Appends (kind, value) to one shared list, so the targets keep the command line's order."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: str | Sequence[Any] | None,
        option_string: str | None = None,
    ) -> None:
        targets = list(getattr(namespace, self.dest, None) or [])
        targets.append((self.const, values))
        setattr(namespace, self.dest, targets)


# The value --fit takes for "fit the grid of cells"; None stays "not given".
FIT_CELLS = "cells"


def _short_digits(text: str) -> bool:
    """Decimal digits few enough to convert (longer ones are past every bound anyway)."""
    return text.isascii() and text.isdigit() and len(text) <= LONGEST_WHOLE


def parse_fit(text: str) -> int | str:
    """'cells' (fit the grid of cells, leaving a margin; 'grid' too) or N, the larger side."""
    if text in (FIT_CELLS, "grid"):
        return FIT_CELLS
    if not _short_digits(text) or not 1 <= int(text) <= MAX_SIDE:
        message = f"{text!r}: give 'cells' or a whole number of cells from 1 to {MAX_SIDE}"
        raise argparse.ArgumentTypeError(message)
    return int(text)


def parse_offset(text: str) -> tuple[int, int]:
    """'COL,ROW': whole cells right and down from the crosshair (negative: left, up)."""
    parts = text.split(",")
    try:
        if len(parts) != 2 or any(len(part) > LONGEST_WHOLE for part in parts):
            raise ValueError
        return int(parts[0]), int(parts[1])
    except ValueError:
        message = f"{text!r}: give COLUMNS,ROWS, whole numbers such as 3,-2 (write --offset=-3,2)"
        raise argparse.ArgumentTypeError(message) from None


def parse_thresholds(text: str) -> tuple[float, ...]:
    try:
        values = [float(part) for part in text.split(",")]
    except ValueError:
        message = f"{text!r}: give lightness values in [0, 1] separated by commas, e.g. 0.3,0.7"
        raise argparse.ArgumentTypeError(message) from None
    try:
        return checked_thresholds(values, "thresholds")
    except ShapeError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def parse_level(text: str) -> int:
    if not _short_digits(text) or int(text) < 1:
        message = f"{text!r}: give a level rank, a whole number >= 1"
        raise argparse.ArgumentTypeError(message)
    return int(text)


def number_argument(
    problem: Callable[[object], str | None], unreadable: str
) -> Callable[[str], float]:
    """An argparse type: a number that `problem` accepts; `unreadable` says what to give
    when the text is no number at all ({text} stands for it)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(unreadable.format(text=repr(text))) from None
        message = problem(value)
        if message is not None:
            raise argparse.ArgumentTypeError(message)
        return value

    return parse


parse_letter_height = number_argument(
    letter_height_problem, "{text}: give the capital height as a number of cells, e.g. 10 or 7.5"
)


def _pattern_colours(spec: str, part: str) -> tuple[str, ...] | None:
    """'red/#00ffff': the colours a pattern cycles through; None where `part` is no colours."""
    from afterimage_video.shapes.svg.csscolour import css_colour, parse_colour

    colours = tuple(part.split("/"))
    known = [parse_colour(colour) is not None for colour in colours]
    if not any(known):
        return None
    if any(_short_digits(colour) for colour in colours):
        message = f"--pattern {spec!r}: {part!r} mixes levels and colours; give one or the other"
        raise ShapeError(message)
    for colour in colours:  # one is a colour: the others must be too, and flat
        css_colour(colour, f"--pattern {spec!r}: the colour")
    return colours


def parse_pattern(spec: str) -> PatternTarget:
    """'checkerboard:2', 'stripes:3:horizontal', 'checkerboard:1:1/3', 'solid:2',
    'checkerboard:1:red/cyan', 'solid:#ff0000' to a pattern."""
    kind, *parts = spec.split(":")
    if not is_pattern_kind(kind):
        message = f"--pattern {spec!r}: unknown pattern {kind!r}; use one of {', '.join(PATTERNS)}"
        raise ShapeError(message)
    period: int | None = None
    direction: Direction = "vertical"
    levels: tuple[int, ...] | None = None
    colours: tuple[str, ...] | None = None
    for part in parts:
        if _short_digits(part) and period is None and 1 <= int(part) <= MAX_SIDE:
            period = int(part)
        elif is_direction(part) and kind == "stripes":
            direction = part
        elif all(_short_digits(level) for level in part.split("/")) and "/" in part:
            levels = tuple(int(level) for level in part.split("/"))
        elif colours is None and (found := _pattern_colours(spec, part)) is not None:
            colours = found
        else:
            message = (
                f"--pattern {spec!r}: cannot read {part!r}; write NAME[:PERIOD][:DIRECTION][:A/B],"
                f" a period of 1 to {MAX_SIDE} cells, e.g. checkerboard:2, stripes:2:horizontal,"
                " checkerboard:1:1/3, checkerboard:1:red/cyan (CSS colours) or solid:2"
            )
            raise ShapeError(message)
    if colours is not None and (levels is not None or (kind == "solid" and period is not None)):
        message = f"--pattern {spec!r}: give levels or colours, not both"
        raise ShapeError(message)
    if kind == "solid":
        # For a solid pattern the number is its level, not a period.
        level = (period,) if period is not None else levels
        return PatternTarget("solid", levels=level, colours=colours)
    return PatternTarget(
        kind, period=period or 1, direction=direction, levels=levels, colours=colours
    )


@dataclass(frozen=True)
class TargetSetting:
    """An option that sets one field of every target of some kinds."""

    flag: str
    kinds: tuple[str, ...]  # the target kinds it applies to
    field: str  # the target spec's field it sets
    symbols: bool = True  # also a (preset) pattern's symbol of those kinds

    @property
    def dest(self) -> str:
        return self.flag.removeprefix("--").replace("-", "_")

    def kinds_text(self) -> str:
        flags = [f"--{kind}" for kind in self.kinds]
        listed = flags[0] if len(flags) == 1 else ", ".join(flags[:-1]) + " and " + flags[-1]
        symbol = (
            " (a preset pattern's symbol too)"
            if self.symbols
            else " (not a preset pattern's symbol: its background is the pattern)"
        )
        return f"{listed} targets{symbol}"


SHAPED = ("text", "svg", "image", "grid")
TARGET_SETTINGS = (
    TargetSetting("--font", ("text",), "font"),
    TargetSetting("--letter-height", ("text",), "letter_height"),
    TargetSetting("--text-level", ("text",), "level"),
    TargetSetting("--background-level", SHAPED, "background", symbols=False),
    TargetSetting("--offset", SHAPED, "offset"),
    TargetSetting("--fit", ("svg", "image"), "fit"),
    TargetSetting("--thresholds", ("image",), "thresholds"),
)


def add_target_options(parser: argparse.ArgumentParser) -> None:
    """The target options of `render`. A setting not given stays None, so that it is known
    whether it was given: only given ones override a preset's targets."""
    _add_targets(parser)
    _add_target_settings(parser)


def _add_targets(parser: argparse.ArgumentParser) -> None:
    """--text, --svg, ...: each one appends a target to `targets`."""
    parser.set_defaults(targets=[])
    for flag, kind, metavar, help_text in TARGET_OPTIONS:
        parser.add_argument(
            flag,
            action=TargetAction,
            dest="targets",
            const=kind,
            metavar=metavar,
            help=f"{help_text}; each is one target, in command-line order",
        )


def _add_target_settings(parser: argparse.ArgumentParser) -> None:
    """--font, --fit, ...: settings of the targets, given once for all of them."""
    add = parser.add_argument
    add(
        "--font",
        type=Path,
        metavar="FILE",
        help="a TTF, OTF, WOFF or WOFF2 font instead of the grid font; FILE.ttc#N for font N"
        " of a collection (from 0)",
    )
    add(
        "--letter-height",
        type=parse_letter_height,
        metavar="CELLS",
        help="capital height in cells (default 10: the grid font's natural size)",
    )
    add(
        "--fit",
        type=parse_fit,
        metavar="cells|N",
        help="--svg/--image size: 'cells' (default; 'grid' too) fills the grid of cells but"
        " a 2-cell margin;"
        " N makes the larger side N cells",
    )
    add(
        "--offset",
        type=parse_offset,
        metavar="COL,ROW",
        help="move --text/--svg/--image/--grid targets by whole cells from the crosshair"
        " (right, down; default 0,0); write --offset=-3,2 for negative columns",
    )
    add(
        "--text-level",
        type=parse_level,
        metavar="N",
        help="level of --text words (default: see docs/shapes.md, Words)",
    )
    add(
        "--background-level",
        type=parse_level,
        metavar="N",
        help="level of the cells outside the shape for --text/--svg/--image/--grid"
        " (default: for words the rule set's most ambiguous level, a2 for f3; for an"
        " SVG its background rectangle's, for a bitmap its edge's, else the best level"
        " no shape takes; a1 for grids)",
    )
    add(
        "--thresholds",
        type=parse_thresholds,
        metavar="T,...",
        help="--image: |A|-1 rising lightness thresholds instead of the nearest level",
    )


def kind_of(spec: TargetSpec) -> str:
    if isinstance(spec, TextTarget):
        return "text"
    if isinstance(spec, SvgTarget):
        return "svg"
    if isinstance(spec, ImageTarget):
        return "image"
    if isinstance(spec, GridTarget):
        return "grid"
    return "pattern"


Given = tuple[tuple[TargetSetting, Any], ...]


def given_settings(args: argparse.Namespace) -> Given:
    """The settings given on the command line, with the values their fields take."""
    given = []
    for setting in TARGET_SETTINGS:
        value = getattr(args, setting.dest, None)
        if value is not None:
            # --fit cells is given, and sets the field to None: fit the grid of cells.
            fit_cells = setting.flag == "--fit" and value == FIT_CELLS
            given.append((setting, None if fit_cells else value))
    return tuple(given)


def _set(spec: SymbolTarget, given: Given, symbol: bool) -> SymbolTarget:
    kind = kind_of(spec)
    changes = {
        setting.field: value
        for setting, value in given
        if kind in setting.kinds and (setting.symbols or not symbol)
    }
    return replace(spec, **changes)


def with_settings(spec: TargetSpec, given: Given) -> TargetSpec:
    """The target with every given setting of its kind (and its symbol's) in place."""
    if isinstance(spec, PatternTarget):
        if spec.symbol is None:
            return spec
        return replace(spec, symbol=_set(spec.symbol, given, symbol=True))
    return _set(spec, given, symbol=False)


def _kinds(targets: Sequence[TargetSpec], symbols: bool) -> set[str]:
    kinds = {kind_of(spec) for spec in targets}
    if symbols:
        kinds |= {
            kind_of(spec.symbol)
            for spec in targets
            if isinstance(spec, PatternTarget) and spec.symbol is not None
        }
    return kinds


def refuse_unused(given: Given, targets: Sequence[TargetSpec]) -> None:
    """A setting for kinds that no target has would change nothing: say so."""
    for setting, _ in given:
        if not set(setting.kinds) & _kinds(targets, setting.symbols):
            shown = ", ".join(spec.label for spec in targets[:4])
            more = f" and {len(targets) - 4} more" if len(targets) > 4 else ""
            message = (
                f"{setting.flag} applies to {setting.kinds_text()}, and no target here is"
                f" one (the targets: {shown}{more}); drop {setting.flag} or add such a target"
            )
            raise InputError(message)


def bare_target(kind: str, value: str) -> TargetSpec:
    """A command-line target with every setting at its default."""
    if kind == "text":
        return TextTarget(value)
    if kind == "svg":
        return SvgTarget(Path(value))
    if kind == "image":
        return ImageTarget(Path(value))
    if kind == "grid":
        return GridTarget(Path(value))
    return parse_pattern(value)


def targets_from_options(args: argparse.Namespace) -> tuple[TargetSpec, ...]:
    """The command line's targets in order, with the settings given; empty if none was given."""
    given = given_settings(args)
    return tuple(with_settings(bare_target(kind, value), given) for kind, value in args.targets)


def sequence_targets(
    args: argparse.Namespace, preset_targets: Sequence[TargetSpec] | None
) -> tuple[TargetSpec, ...]:
    """The command line's targets if it gives any, else the preset's; with the settings given.

    A setting given for kinds that none of these targets has is refused.
    """
    given = given_settings(args)
    own = tuple(bare_target(kind, value) for kind, value in args.targets)
    targets = tuple(with_settings(spec, given) for spec in own or preset_targets or ())
    if targets:
        refuse_unused(given, targets)
    return targets
