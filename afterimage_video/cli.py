"""The command line: parses arguments, builds settings, calls the pipeline and writers.

Any :class:`AfterimageError` ends the run with exit status 2 and one
``afterimage-video: error: ...`` line, nothing written at the outputs.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from .atomic import Writer, write_all
from .errors import AfterimageError, InputError
from .grid import Geometry, parse_size
from .manifest import json_writer, manifest, manifest_path, package_version
from .pipeline import DEFAULT_BLUR, DEFAULT_SEED, RenderSettings, render
from .rules import BUILTIN_RULE_SETS, RuleSet, describe_pair, resolve_rule_set, to_grey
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
    show = rules_commands.add_parser("show", help="one rule set's pairs and properties")
    show.add_argument("name", metavar="NAME|FILE", help="f1..f6 or a rule-set .toml file")
    show.add_argument("--json", action="store_true", help="print JSON")
    rules_commands.add_parser("list", help="the built-in rule sets")
    return parser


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
    )


def run_render(args: argparse.Namespace) -> None:
    if args.output is None and args.stills is None:
        message = "nothing to write: give -o OUT and/or --stills DIR"
        raise InputError(message)
    rendered = render(settings_from_args(args))
    outputs: dict[Path, Writer] = {}
    if args.stills is not None:
        outputs.update(still_writers(args.stills, rendered.stills()))
    if args.output is not None:
        outputs[manifest_path(args.output)] = json_writer(manifest(rendered))
    write_all(outputs)


def rule_set_table(rules: RuleSet) -> str:
    lines = [f"rule set {rules.name}: {len(rules.pairs)} pairs, {rules.levels} levels"]
    lines.append("  bias  trigger  level   (8-bit greys: bias, trigger)")
    for pair in rules.pairs:
        greys = f"({to_grey(pair.bias)}, {to_grey(pair.trigger)})"
        lines.append(f"  {pair.bias:<5g} {pair.trigger:<8g} a{pair.rank:<6} {greys}")
    lines.append("  " + "; ".join(describe_pair(pair) for pair in rules.pairs))
    return "\n".join(lines)


def rule_set_document(rules: RuleSet) -> dict[str, object]:
    return {"name": rules.name, "pairs": rules.as_triples(), "levels": rules.levels}


def run_rules(args: argparse.Namespace) -> None:
    if args.rules_command == "list":
        for rules in BUILTIN_RULE_SETS.values():
            print(f"{rules.name}  " + "; ".join(describe_pair(pair) for pair in rules.pairs))
        return
    rules = resolve_rule_set(args.name)
    if args.json:
        print(json.dumps(rule_set_document(rules), indent=2))
    else:
        print(rule_set_table(rules))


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
