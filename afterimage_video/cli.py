"""The command line: parses arguments, builds settings, calls the pipeline and writers.

Any :class:`AfterimageError` ends the run with exit status 2 and one
``afterimage-video: error: ...`` line, nothing written at the outputs.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

from .atomic import Writer, write_all
from .diagrams import diagram_writer
from .errors import AfterimageError, InputError
from .grid import Geometry, parse_size
from .manifest import json_writer, manifest, manifest_path, package_version, to_json
from .naive_model import check
from .pipeline import DEFAULT_BLUR, DEFAULT_SEED, RenderSettings, render
from .rules import BUILTIN_RULE_SETS, resolve_rule_set
from .rules_report import list_text, report_document, report_text
from .sheets import sheet_writer
from .stills import still_writers
from .target_options import add_target_options, targets_from_options
from .text import DEFAULT_LETTER_HEIGHT

PROG = "afterimage-video"


class Parser(argparse.ArgumentParser):
    """argparse, but every error line starts with the program's name, subcommand or not."""

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(2, f"{PROG}: error: {message}\n")


def build_parser() -> Parser:
    parser = Parser(prog=PROG, description="Videos whose shapes are seen only in the afterimage.")
    parser.add_argument("--version", action="version", version=f"{PROG} {package_version()}")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    _add_render(commands.add_parser("render", help="make the bias and trigger images"))
    rules = commands.add_parser("rules", help="the rule sets and their properties")
    rules_commands = rules.add_subparsers(dest="rules_command", required=True, parser_class=Parser)
    _add_rules_commands(rules_commands)
    return parser


def _add_rules_commands(rules_commands: Any) -> None:
    show = rules_commands.add_parser("show", help="one rule set's pairs and properties")
    show.add_argument("name", metavar="NAME|FILE", help="f1..f6 or a rule-set .toml file")
    show.add_argument("--json", action="store_true", help="print JSON")
    rules_commands.add_parser("list", help="the built-in rule sets")
    diagram = rules_commands.add_parser("diagram", help="draw a rule set like Figures 4-10")
    diagram.add_argument("name", metavar="NAME|FILE", help="f1..f6 or a rule-set .toml file")
    diagram.add_argument(
        "-o",
        "--output",
        type=Path,
        action="append",
        required=True,
        metavar="OUT.png|OUT.svg",
        help="diagram file; repeat for both formats",
    )


def _add_sheet_options(add: Any) -> None:
    add("--sheet", type=Path, metavar="SHEET.png", help="contact sheet: bias, triggers, targets")
    add(
        "--sheet-crop",
        metavar="WxH",
        help="crop the sheet's images to their middle WxH px around the crosshair",
    )
    add(
        "--ignore-naive-model",
        action="store_true",
        help="render a rule set even if its pairs contradict the naive model (Section 2.3)",
    )


def _add_render(render_parser: argparse.ArgumentParser) -> None:
    add_target_options(render_parser)
    add = render_parser.add_argument
    add("--rules", default="f6", metavar="f1..f6|RULES.toml", help="rule set (default f6)")
    add("--seed", type=int, default=DEFAULT_SEED, help="seed of the random pair choice")
    add("--square", type=int, default=25, metavar="M", help="cell size m in px (default 25)")
    add("--blur", type=int, default=DEFAULT_BLUR, metavar="N", help="trigger box blur n (13)")
    add("--size", default="800x600", metavar="WxH", help="image size (default 800x600)")
    add("--font", type=Path, metavar="FILE", help="a TTF/OTF font instead of the grid font")
    add(
        "--letter-height",
        type=float,
        default=DEFAULT_LETTER_HEIGHT,
        metavar="CELLS",
        help="capital height in cells (default 10: the grid font's natural size)",
    )
    add("--stills", type=Path, metavar="DIR", help="write bias.png, trigger-K.png, target-K.png")
    add("-o", "--output", type=Path, metavar="OUT", help="output file; OUT.json is the manifest")
    _add_sheet_options(add)


def settings_from_args(args: argparse.Namespace) -> RenderSettings:
    targets = targets_from_options(args)
    if not targets:
        message = (
            "no target given: use --text WORD, --svg FILE, --image FILE, --grid FILE or"
            " --pattern SPEC (two or more make a multi-trigger sequence)"
        )
        raise InputError(message)
    width, height = parse_size(args.size)
    return RenderSettings(
        targets=targets,
        rules=resolve_rule_set(args.rules),
        seed=args.seed,
        geometry=Geometry(width, height, args.square),
        blur=args.blur,
        ignore_naive_model=args.ignore_naive_model,
    )


def run_render(args: argparse.Namespace) -> None:
    if args.output is None and args.stills is None and args.sheet is None:
        message = "nothing to write: give -o OUT and/or --stills DIR (or --sheet SHEET.png)"
        raise InputError(message)
    crop = _sheet_crop(args)
    rendered = render(settings_from_args(args))
    outputs: dict[Path, Writer] = {}
    if args.sheet is not None:
        outputs[args.sheet] = sheet_writer(rendered, crop)
    if args.stills is not None:
        outputs.update(still_writers(args.stills, rendered.stills()))
    if args.output is not None:
        outputs[manifest_path(args.output)] = json_writer(manifest(rendered))
    write_all(outputs)


def _sheet_crop(args: argparse.Namespace) -> tuple[int, int] | None:
    if args.sheet_crop is None:
        return None
    if args.sheet is None:
        message = "--sheet-crop needs --sheet SHEET.png"
        raise InputError(message)
    return parse_size(args.sheet_crop)


def run_rules(args: argparse.Namespace) -> None:
    if args.rules_command == "list":
        print(list_text(BUILTIN_RULE_SETS.values()))
        return
    rules = resolve_rule_set(args.name)
    if args.rules_command == "diagram":
        write_all({path: diagram_writer(rules, path) for path in args.output})
        return
    if args.json:
        print(to_json(report_document(rules)))
    else:
        print(report_text(rules))
    found = check(rules)
    if not found.consistent:
        first = found.contradictions[0].message
        warning = f"rule set {rules.name!r} contradicts the naive model: {first}"
        print(f"{PROG}: warning: {warning}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "render":
            run_render(args)
        else:
            run_rules(args)
    except AfterimageError as error:
        parser.exit(2, f"{PROG}: error: {error}\n")
    return 0
