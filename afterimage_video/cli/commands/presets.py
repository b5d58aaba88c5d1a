"""`afterimage-video presets list|export`: the packaged presets (the paper's sequences), and
rendering a batch of them into a folder, each in a process of its own."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from afterimage_video.cli.options.render import add_allow_outside
from afterimage_video.cli.parser import subcommands
from afterimage_video.cli.terminal import say, tell
from afterimage_video.errors import InputError
from afterimage_video.program import PROG


def add_presets(presets: argparse.ArgumentParser) -> None:
    commands = subcommands(presets, "presets_command")
    listing = commands.add_parser("list", help="the presets, one line each")
    listing.add_argument(
        "--dir", type=Path, help="a folder of presets (default: the packaged ones)"
    )
    exporting = commands.add_parser(
        "export",
        help="render presets into a folder (clip + manifest), skipping up-to-date ones",
        description="Render each preset into OUT/NAME.mp4 (or .gif, as the preset says) and its"
        " manifest OUT/NAME.json, NAME being the preset's file name. A preset whose manifest"
        " records the same inputs and code is up to date and skipped. Each failing preset is"
        " reported on its own line and the others are exported.",
    )
    exporting.add_argument(
        "presets",
        nargs="*",
        metavar="PRESET",
        help="a preset file, or the name of a packaged preset (presets list shows them);"
        " default: every packaged preset",
    )
    exporting.add_argument(
        "--out",
        type=Path,
        default=Path("videos"),
        metavar="OUT",
        help="the folder to write into, made if missing (default: videos)",
    )
    exporting.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 1,
        metavar="N",
        help="how many presets to render at once, each in its own process (default: the"
        f" number of processors, {os.cpu_count() or 1})",
    )
    exporting.add_argument(
        "--force",
        action="store_true",
        help="render every preset, even those whose output is up to date",
    )
    add_allow_outside(exporting.add_argument)


def run_presets(args: argparse.Namespace) -> int:
    from afterimage_video.sequences.catalogue import (
        find_preset,
        packaged_presets_dir,
        preset_files,
        preset_title,
    )

    if args.presets_command == "list":
        directory = args.dir or packaged_presets_dir()
        paths = preset_files(directory)
        width = max((len(path.stem) for path in paths), default=0)
        for path in paths:
            say(f"{path.stem:<{width}}  {preset_title(path)}")
        return 0
    if args.jobs < 1:
        message = f"--jobs {args.jobs}: give at least 1"
        raise InputError(message)
    from afterimage_video.output.export.atomic import check_output_folder
    from afterimage_video.sequences.batch import (
        check_output_names,
        distinct_presets,
        export_presets,
    )

    named = [find_preset(name) for name in args.presets]
    paths = distinct_presets(named or preset_files(packaged_presets_dir()))
    check_output_names(paths, args.out)
    check_output_folder(args.out)
    outcomes = export_presets(
        paths, args.out, args.jobs, args.force, _progress, args.allow_outside_paths
    )
    failed = [outcome for outcome in outcomes if outcome.status == "failed"]
    for outcome in failed:
        tell(f"{PROG}: error: {outcome.name}: {outcome.detail}")
    # Bad input is exit status 2, as everywhere; an unexpected exception is a bug: 1.
    if any(outcome.is_bug for outcome in failed):
        return 1
    return 2 if failed else 0


def _progress(line: str) -> None:
    tell(line, keep_newlines=True)  # a bug's traceback comes in one piece
