"""A colour render's manifest and contact sheet: the grey keys, with the rule set and targets
per channel.

``rules`` is ``{name, channels}``: the name as --rules takes it (f6, or f6,f2,f6) and
each channel's ``{channel, name, pairs, seed}``, the seed being the entropy its
choices were drawn from (rules/colour.py). ``targets`` holds each target as three
grids of ranks, one a channel, in the basis's order; ``colour`` names the basis,
the target colours as given, and every reachable colour (each channel's level and
the sRGB value a target image shows it as).
"""

from __future__ import annotations

from typing import Any

from afterimage_video.program import package_version
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rules.colour import ChannelRules, channel_seed
from afterimage_video.shapes.colour import hex_colour, reachable_rgb


def colour_manifest(rendered: Rendered, channels: ChannelRules) -> dict[str, Any]:
    settings = rendered.settings
    geometry = settings.geometry
    colours = settings.target_colours
    return {
        "version": package_version(),
        "size": [geometry.width, geometry.height],
        "square": geometry.square,
        "grid": [geometry.columns, geometry.rows],
        "blur": settings.blur,
        "seed": settings.seed,
        "rules": {
            "name": channels.name,
            "channels": [
                {
                    "channel": name,
                    "name": rules.name,
                    "pairs": rules.as_triples(),
                    "seed": list(channel_seed(settings.seed, index)),
                }
                for index, (name, rules) in enumerate(
                    zip(channels.channel_names, channels.rules, strict=True)
                )
            ],
        },
        "colour": {
            "channels": channels.basis,
            "text_colour": None if colours is None else colours.text,
            "background_colour": None if colours is None else colours.background,
            "reachable": [
                {
                    "levels": list(ranks),
                    "shown_as": hex_colour(reachable_rgb(ranks, channels.levels, channels.basis)),
                }
                for ranks in channels.reachable
            ],
        },
        "targets": [grid.tolist() for grid in rendered.targets],
    }


def colour_sheet_text(rendered: Rendered, channels: ChannelRules) -> tuple[str, str]:
    """A colour render's sheet title (the rule set per channel, the basis) and legend."""
    settings = rendered.settings
    title = (
        f"colour ({channels.basis}): {channels.describe()}, seed {settings.seed}, square"
        f" {settings.geometry.square} px, blur {settings.blur}"
    )
    legend = (
        "targets: each channel's a1 dark to its top level full, so a target shows the"
        f" reachable colours ({len(channels.reachable)})"
    )
    return title, legend
