"""The render command's target options: which shapes, in which order, at which levels.

Every ``--text``/``--svg``/``--image``/``--grid``/``--pattern`` is one target,
collected in command-line order into ``args.targets`` as (kind, value)
pairs; the other options here apply to every target of the kinds they name.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .errors import ShapeError
from .fit import NO_OFFSET, Offset
from .patterns import DIRECTIONS, PATTERNS
from .target import (
    GridTarget,
    ImageTarget,
    PatternTarget,
    SvgTarget,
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
        " add :A/B to choose the levels, e.g. checkerboard:2:1/3",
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


def parse_fit(text: str) -> int | None:
    """'cells' (fit the grid of cells, leaving a margin; 'grid' too) or N, the larger side."""
    if text in ("cells", "grid"):
        return None
    if not text.isdigit() or int(text) < 1:
        message = f"{text!r}: give 'cells' or a whole number of cells >= 1"
        raise argparse.ArgumentTypeError(message)
    return int(text)


def parse_offset(text: str) -> Offset:
    """'COL,ROW': whole cells right and down from the crosshair (negative: left, up)."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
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
    if not text.isdigit() or int(text) < 1:
        message = f"{text!r}: give a level rank, a whole number >= 1"
        raise argparse.ArgumentTypeError(message)
    return int(text)


def parse_pattern(spec: str) -> PatternTarget:
    """'checkerboard:2', 'stripes:3:horizontal', 'checkerboard:1:1/3', 'solid:2' to a pattern."""
    kind, *parts = spec.split(":")
    if kind not in PATTERNS:
        message = f"--pattern {spec!r}: unknown pattern {kind!r}; use one of {', '.join(PATTERNS)}"
        raise ShapeError(message)
    period: int | None = None
    direction = "vertical"
    levels: tuple[int, ...] | None = None
    for part in parts:
        if part.isdigit() and period is None and int(part) >= 1:
            period = int(part)
        elif part in DIRECTIONS and kind == "stripes":
            direction = part
        elif all(level.isdigit() for level in part.split("/")) and "/" in part:
            levels = tuple(int(level) for level in part.split("/"))
        else:
            message = (
                f"--pattern {spec!r}: cannot read {part!r}; write NAME[:PERIOD][:DIRECTION][:A/B],"
                " e.g. checkerboard:2, stripes:2:horizontal, checkerboard:1:1/3 or solid:2"
            )
            raise ShapeError(message)
    if kind == "solid":
        # For a solid pattern the number is its level, not a period.
        return PatternTarget("solid", levels=(period,) if period is not None else levels)
    return PatternTarget(kind, period=period or 1, direction=direction, levels=levels)


def add_target_options(parser: argparse.ArgumentParser) -> None:
    """The target options of `render`; --font and --letter-height stay with the command."""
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
    add = parser.add_argument
    add(
        "--fit",
        type=parse_fit,
        default=None,
        metavar="cells|N",
        help="--svg/--image size: 'cells' (default; 'grid' too) fills the grid of cells but"
        " a 2-cell margin;"
        " N makes the larger side N cells",
    )
    add(
        "--offset",
        type=parse_offset,
        default=NO_OFFSET,
        metavar="COL,ROW",
        help="move --text/--svg/--image/--grid targets by whole cells from the crosshair"
        " (right, down); write --offset=-3,2 for negative columns",
    )
    add(
        "--text-level",
        type=parse_level,
        metavar="N",
        help="level of --text words (default: see README)",
    )
    add(
        "--background-level",
        type=parse_level,
        metavar="N",
        help="level of the cells outside the shape for --text/--svg/--image/--grid"
        " (default 1; for text the rule set's most ambiguous level, a2 for f3)",
    )
    add(
        "--thresholds",
        type=parse_thresholds,
        metavar="T,...",
        help="--image: |A|-1 rising lightness thresholds instead of the nearest level",
    )


def target_from_option(kind: str, value: str, args: argparse.Namespace) -> TargetSpec:
    """One command-line target, with the options that apply to its kind."""
    background = args.background_level
    if kind == "text":
        return TextTarget(
            value, args.font, args.letter_height, args.text_level, background, args.offset
        )
    if kind == "svg":
        return SvgTarget(Path(value), args.fit, args.offset, background=background)
    if kind == "image":
        return ImageTarget(Path(value), args.fit, args.offset, args.thresholds, background)
    if kind == "grid":
        return GridTarget(Path(value), offset=args.offset, background=background)
    return parse_pattern(value)


def targets_from_options(args: argparse.Namespace) -> tuple[TargetSpec, ...]:
    """The command line's targets in order; empty if none was given."""
    return tuple(target_from_option(kind, value, args) for kind, value in args.targets)
