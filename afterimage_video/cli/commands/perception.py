"""The command line of the perception stage: `audit`, `model show` and `model fit`, and
`render --audit`."""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from typing import TYPE_CHECKING

from afterimage_video.cli.parser import subcommands
from afterimage_video.cli.terminal import say

if TYPE_CHECKING:
    from afterimage_video.perception.audit import Audit
    from afterimage_video.perception.colour import ColourAudit
    from afterimage_video.sequences.options import SequenceOptions


def add_audit(audit: argparse.ArgumentParser) -> None:
    """`audit` takes what render takes, and these two."""
    from afterimage_video.cli.options.render import add_render_options

    add_render_options(audit)
    add = audit.add_argument
    add("--json", action="store_true", help="print JSON")
    add("--no-ocr", action="store_true", help="score the images only, without tesseract")


def audited(
    options: SequenceOptions, ocr: bool = True, ignore_naive_model: bool = False
) -> Audit | ColourAudit:
    """The audit of the sequence `options` describe, at its own timing and viewing."""
    from afterimage_video.output.timing.timeline import plan
    from afterimage_video.output.writers.previews import timeline_seconds
    from afterimage_video.perception.predicted import audit_any
    from afterimage_video.rendering.pipeline import render
    from afterimage_video.sequences.options import render_settings, video_request

    settings = replace(render_settings(options), ignore_naive_model=ignore_naive_model)
    rendered = render(settings)
    timing = video_request(options, None, None).timing
    timeline = plan(timing, len(rendered.trigger_images)).timeline
    return audit_any(rendered, timeline_seconds(timeline), viewing=options.viewing, ocr=ocr)


def run_audit(args: argparse.Namespace) -> int:
    """`audit`: exit 0 when every target is exclusive to the afterimage, 1 when one is not."""
    from afterimage_video.cli.options.render import combined_options
    from afterimage_video.errors import InputError
    from afterimage_video.perception.predicted import audit_outputs
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS

    writing = [
        ("-o", args.output),
        ("--stills", args.stills),
        ("--sheet", args.sheet),
        ("--preview", args.preview),
        ("--preview-video", args.preview_video),
    ]
    written = [flag for flag, value in writing if value is not None]
    if written:
        message = (
            f"audit writes nothing, so {written[0]} has no use there; give it to render, with"
            " --audit to audit after rendering"
        )
        raise InputError(message)
    options = combined_options(args)[0]
    audit = audited(options, not args.no_ocr, args.ignore_naive_model)
    rules = (options.rules or BUILTIN_RULE_SETS["f6"]).name
    if options.channel_rules is not None:
        rules = ",".join(found.name for found in options.channel_rules)
    shown = audit_outputs(audit, rules)
    say(json.dumps(shown["document"], indent=2) if args.json else shown["text"])
    return 0 if audit.exclusive else 1


def render_audit_warnings(
    options: SequenceOptions, ignore_naive_model: bool = False
) -> tuple[str, ...]:
    """`render --audit`: a warning for each target the audit finds not exclusive."""
    from afterimage_video.perception.predicted import audit_outputs

    audit = audited(options, ignore_naive_model=ignore_naive_model)
    warnings: tuple[str, ...] = audit_outputs(audit, "")["warnings"]
    return warnings


def add_model(model: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.commands.calibrate import add_model_fit

    model_commands = subcommands(model, "model_command")
    show = model_commands.add_parser(
        "show", help="a rule set's fitted k, predicted intensities and contrast"
    )
    show.add_argument(
        "name",
        nargs="?",
        metavar="f1..f6|FILE",
        help="a built-in rule set or a rule-set .toml file (default: a table of f1..f6)",
    )
    show.add_argument("--json", action="store_true", help="print JSON")
    add_model_fit(model_commands)


def run_model(args: argparse.Namespace) -> int:
    if args.model_command == "fit":
        from afterimage_video.cli.commands.calibrate import run_model_fit

        say(run_model_fit(args))
    else:
        say(model_text(args))
    return 0


def model_text(args: argparse.Namespace) -> str:
    """What `model show` prints: one rule set's fit, or a table of the built-in ones."""
    # Only here: the model brings in numpy, which no other command's start-up needs.
    from afterimage_video.perception.fit import fit_rule_set
    from afterimage_video.perception.report import fit_document, fit_text, table_text
    from afterimage_video.rules.ruleset import BUILTIN_RULE_SETS, resolve_rule_set

    if args.name is None:
        fits = [fit_rule_set(rules) for rules in BUILTIN_RULE_SETS.values()]
        if args.json:
            return json.dumps([fit_document(fit) for fit in fits], indent=2)
        return table_text(fits)
    fit = fit_rule_set(resolve_rule_set(args.name))
    return json.dumps(fit_document(fit), indent=2) if args.json else fit_text(fit)
