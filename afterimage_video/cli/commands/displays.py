"""`displays list` and `displays show NAME|FILE [--json]`: the display profiles."""

from __future__ import annotations

import argparse

from afterimage_video.cli.parser import subcommands
from afterimage_video.cli.terminal import say


def add_displays(displays: argparse.ArgumentParser) -> None:
    commands = subcommands(displays, "displays_command")
    commands.add_parser("list", help="the shipped profiles: the paper's two displays")
    show = commands.add_parser("show", help="one profile: viewing, gamma, tuned rule sets")
    show.add_argument("name", metavar="NAME|FILE", help="a shipped profile's name or a .toml file")
    show.add_argument("--json", action="store_true", help="print JSON")


def run_displays(args: argparse.Namespace) -> int:
    say(displays_text(args))
    return 0


def displays_text(args: argparse.Namespace) -> str:
    """What `displays list` or `displays show` prints."""
    # Imported here, as every command imports its own modules (cli/main.py).
    from afterimage_video.output.writers.manifest import to_json
    from afterimage_video.rendering.display import (
        find_display,
        load_display,
        profile_document,
        profile_lines,
        shipped_display_files,
    )

    if args.displays_command == "list":
        profiles = [load_display(path) for path in shipped_display_files()]
        width = max(len(profile.name) for profile in profiles)
        return "\n".join(
            f"{profile.name:<{width}}  {profile.viewing.text:>7}  {profile.description}"
            for profile in profiles
        )
    profile = load_display(find_display(args.name))
    if args.json:
        return to_json(profile_document(profile))
    return "\n".join(profile_lines(profile))
