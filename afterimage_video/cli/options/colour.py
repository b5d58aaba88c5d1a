"""render's colour options: --channels, --text-colour, --background-colour (and --rules with
one rule set per channel, f6,f2,f6). See docs/colour.md."""

from __future__ import annotations

import argparse
from typing import Any

from afterimage_video.errors import RuleSetError


def add_colour_options(add: Any) -> None:
    add(
        "--channels",
        choices=("rgb", "lms"),
        help="colour: the method in three channels, the display's primaries (rgb, the default"
        " basis once colour is on) or the cone classes (lms); default grey",
    )
    add(
        "--text-colour",
        metavar="CSS",
        help="colour of --text words (default white); turns colour on",
    )
    add(
        "--background-colour",
        metavar="CSS",
        help="colour of the cells outside the shapes (default black, or an SVG's background"
        " rectangle); turns colour on",
    )


def colour_args(args: argparse.Namespace) -> dict[str, Any]:
    """The colour fields of SequenceOptions that the command line gives (None: not given)."""
    from afterimage_video.rules.colour import (
        is_colour_rules_text,
        resolve_channel_rules,
        split_rule_names,
    )
    from afterimage_video.sequences.colour import checked_colour

    rules = getattr(args, "rules", None)
    channel_rules = None
    if rules is not None and is_colour_rules_text(rules):
        try:
            channel_rules = resolve_channel_rules(split_rule_names(rules))
        except RuleSetError as error:
            message = str(error) if str(error).startswith("--rules") else f"--rules: {error}"
            raise RuleSetError(message) from None
    found: dict[str, Any] = {
        "channels": getattr(args, "channels", None),
        "channel_rules": channel_rules,
    }
    for key, flag in (
        ("text_colour", "--text-colour"),
        ("background_colour", "--background-colour"),
    ):
        value = getattr(args, key, None)
        found[key] = None if value is None else checked_colour(value, flag)
    return found


def show_colour_rules(name: str, basis: str, as_json: bool) -> str:
    """`rules show f6,f2,f6 [--channels lms]`: each channel's properties and luminance's."""
    from afterimage_video.output.writers.manifest import to_json
    from afterimage_video.rules.colour import channel_rules
    from afterimage_video.rules.colourcheck import colour_report_document, colour_report_text
    from afterimage_video.sequences.colour import checked_basis

    channels = channel_rules(name, checked_basis(basis, "--channels"), "rules show")
    if as_json:
        return to_json(colour_report_document(channels))
    return colour_report_text(channels)
