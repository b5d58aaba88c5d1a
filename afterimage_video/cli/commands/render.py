"""`afterimage-video render`: the bias and trigger images, timed and written as a video, its
stills, contact sheet and previews, with its manifest."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace

from afterimage_video.cli.options.render import add_render_options, combined_options, given_inputs
from afterimage_video.cli.progress import progress_on
from afterimage_video.cli.terminal import tell
from afterimage_video.errors import InputError
from afterimage_video.program import PROG

NOTHING_TO_DO = (
    "nothing to do: give a target (--text WORD, --svg FILE, --image FILE, --grid FILE,"
    " --pattern SPEC, or a PRESET) and an output (-o OUT.mp4|OUT.gif|OUT.json, --stills DIR"
    " or --sheet SHEET.png); e.g. render --text hello -o hello.mp4"
)


def add_render(render: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.commands.xr import add_xr_distance

    add_render_options(render)
    add_xr_distance(render.add_argument)


def run_render(args: argparse.Namespace) -> int:
    from afterimage_video.cli.options.delivery import with_delivery
    from afterimage_video.output.export.export import export
    from afterimage_video.sequences.options import display_notes, render_settings, video_request

    wanted = (args.output, args.stills, args.sheet, args.preview, args.preview_video)
    no_output = all(path is None for path in wanted)
    if no_output and args.preset is None and not args.targets:
        raise InputError(NOTHING_TO_DO)
    if no_output:
        message = "nothing to write: give -o OUT and/or --stills DIR (or --sheet SHEET.png)"
        raise InputError(message)
    crop = _sheet_crop(args)
    options, unused = combined_options(args)
    request = replace(
        video_request(options, args.output, args.stills),
        sheet=args.sheet,
        sheet_crop=crop,
        preview=args.preview,
        preview_video=args.preview_video,
        viewing=options.viewing,
        inputs=given_inputs(args),
    )
    request = replace(with_delivery(request, args), xr_distance=args.xr_distance)
    settings = replace(render_settings(options), ignore_naive_model=args.ignore_naive_model)
    with progress_on(sys.stderr) as progress:
        notes = (*unused, *export(settings, replace(request, progress=progress)))
    notes = (*display_notes(options), *notes)
    for note in notes:
        tell(f"{PROG}: note: {note}")
    if args.audit:
        from afterimage_video.cli.commands.perception import render_audit_warnings

        for warning in render_audit_warnings(options, args.ignore_naive_model):
            tell(f"{PROG}: warning: audit: {warning}")
    return 0


def _sheet_crop(args: argparse.Namespace) -> tuple[int, int] | None:
    if args.sheet_crop is None:
        return None
    if args.sheet is None:
        message = "--sheet-crop needs --sheet SHEET.png"
        raise InputError(message)
    from afterimage_video.grid import parse_size

    return parse_size(args.sheet_crop, "--sheet-crop")
