"""`afterimage-video playlist SHOW.toml -o show.mp4`: several sequences in one file."""

from __future__ import annotations

import argparse
from pathlib import Path

from afterimage_video.cli.terminal import tell_notes


def add_playlist(playlist: argparse.ArgumentParser) -> None:
    from afterimage_video.cli.options.delivery import PROFILE_HELP

    playlist.add_argument("playlist", type=Path, metavar="SHOW.toml", help="the playlist file")
    playlist.add_argument(
        "-o",
        "--output",
        type=Path,
        required=True,
        metavar="OUT",
        help="OUT.mp4, OUT.mov, OUT.mkv, FOLDER/frame-%%06d.png or OUT.glb (OUT.gltf), plus"
        " the manifest OUT.json",
    )
    from afterimage_video.cli.commands.xr import add_xr_distance
    from afterimage_video.output.export.formats import ALL_PROFILES

    playlist.add_argument("--profile", choices=ALL_PROFILES, help=PROFILE_HELP)
    add_xr_distance(playlist.add_argument)


def run_playlist(args: argparse.Namespace) -> int:
    tell_notes(write_playlist(args))
    return 0


def write_playlist(args: argparse.Namespace) -> tuple[str, ...]:
    """The playlist rendered to -o, with its manifest; returns the notes for stderr."""
    from afterimage_video.errors import InputError
    from afterimage_video.output.export.formats import format_of, profile_problem
    from afterimage_video.sequences.playlist import load_playlist, render_playlist

    fmt = format_of(args.output)
    if args.profile is not None and fmt is not None:
        problem = profile_problem(args.profile, fmt)
        if problem is not None:
            raise InputError(f"--profile: {problem}")
    playlist = load_playlist(args.playlist)
    return render_playlist(playlist, args.output, args.profile, args.xr_distance)
