"""`afterimage-video xr ... -o show.html`: the WebXR page; and render's --xr-distance.

`xr` takes what `player` takes (render's options: targets, rule set, timing, rests and
cards, --viewing and --display; or --playlist) and --xr-distance; the options only a video
file uses are hidden and refused, as the player refuses them. `render ... -o scene.glb` takes
--xr-distance too (add_xr_distance, called by cli/commands/render.py).
"""

from __future__ import annotations

import argparse
from fractions import Fraction
from typing import Any

from afterimage_video.cli.terminal import tell_notes
from afterimage_video.errors import InputError


def distance_argument(text: str) -> Fraction:
    """An argparse type: a distance in metres (scene/geometry.parse_distance)."""
    from afterimage_video.output.scene.geometry import parse_distance

    try:
        return parse_distance(text)
    except InputError as error:
        raise argparse.ArgumentTypeError(str(error).removeprefix("--xr-distance ")) from None


def add_xr_distance(add: Any) -> None:
    add(
        "--xr-distance",
        type=distance_argument,
        metavar="M",
        help="glTF scene and xr page: the quads' distance from the eye in metres, 0.1..100"
        " (default 1); their size keeps the visual angle of --viewing or --display (the"
        " paper's 98 dpi from 60 cm without either)",
    )


def add_xr(xr: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.commands.pages import add_playlist_option, hide_video_options
    from afterimage_video.cli.options.render import add_render_options

    add_render_options(xr)
    add_xr_distance(xr.add_argument)
    add_playlist_option(xr)
    hide_video_options(xr)


def run_xr(args: argparse.Namespace) -> int:
    from afterimage_video.cli.commands.pages import (
        page_output,
        player_sequence,
        playlist_of,
        text_writer,
    )
    from afterimage_video.output.export.atomic import write_all
    from afterimage_video.output.scene.geometry import DEFAULT_DISTANCE_M
    from afterimage_video.sequences.playlist import playlist_notes
    from afterimage_video.web.xr import xr_html, xr_playlist_html

    output = page_output(args.output)
    distance = args.xr_distance or DEFAULT_DISTANCE_M
    if args.playlist is not None:
        playlist = playlist_of(args, output)
        write_all({output: text_writer(xr_playlist_html(playlist, distance))})
        tell_notes(playlist_notes(playlist))
        return 0
    sequence = player_sequence(args, output)
    html = xr_html(
        sequence.rendered, sequence.timing, sequence.title, sequence.exhibition,
        sequence.viewing, distance,
    )  # fmt: skip
    write_all({output: text_writer(html)})
    tell_notes(sequence.notes)
    return 0
