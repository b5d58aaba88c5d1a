"""`afterimage-video rules list|show|diagram|construct`: the rule sets, their properties
(Section 2.4), their diagrams (Figures 4-10), and one built for a display."""

from __future__ import annotations

import argparse
from pathlib import Path

from afterimage_video.cli.parser import subcommands
from afterimage_video.cli.terminal import say, tell
from afterimage_video.program import PROG


def add_rules(rules: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.commands.calibrate import add_rules_construct

    rules_commands = subcommands(rules, "rules_command")
    show = rules_commands.add_parser("show", help="one rule set's pairs and properties")
    show.add_argument(
        "name",
        metavar="NAME|FILE",
        help="f1..f6 or a rule-set .toml file; for colour one a channel, f6,f2,f6",
    )
    show.add_argument("--json", action="store_true", help="print JSON")
    show.add_argument(
        "--channels",
        choices=("rgb", "lms"),
        help="show it as a colour rule set in this basis: each channel, and luminance",
    )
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
    add_rules_construct(rules_commands)


def run_rules(args: argparse.Namespace) -> int:
    from afterimage_video.rules.report import list_text, report_document, report_text
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, resolve_rule_set

    if args.rules_command == "list":
        say(list_text(BUILTIN_RULE_SETS.values()))
        return 0
    if args.rules_command == "construct":
        from afterimage_video.cli.commands.calibrate import run_rules_construct

        say(run_rules_construct(args))
        return 0
    if args.rules_command == "diagram" and args.name not in BUILTIN_RULE_SETS:
        from afterimage_video.output.export.clash import Written, refuse_clashes

        written = [Written("-o", path) for path in args.output]
        refuse_clashes(written, [("the rule-set file", Path(args.name))])
    if args.rules_command == "show" and (args.channels or "," in args.name):
        from afterimage_video.cli.options.colour import show_colour_rules

        say(show_colour_rules(args.name, args.channels or "rgb", args.json))
        return 0
    rules = resolve_rule_set(args.name)
    if args.rules_command == "diagram":
        from afterimage_video.output.export.atomic import write_all
        from afterimage_video.rules.diagrams import diagram_writer

        write_all({path: diagram_writer(rules, path) for path in args.output})
        return 0
    if args.json:
        from afterimage_video.output.writers.manifest import to_json

        say(to_json(report_document(rules)))
    else:
        say(report_text(rules))
    from afterimage_video.rules.naive_model import check

    found = check(rules)
    if not found.consistent:
        first = found.contradictions[0].message
        warning = f"rule set {rules.name!r} contradicts the naive model: {first}"
        tell(f"{PROG}: warning: {warning}")
    return 0
