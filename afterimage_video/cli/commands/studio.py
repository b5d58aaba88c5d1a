"""`studio`: the local web app for live experimentation (afterimage_video/studio/)."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from afterimage_video.cli.terminal import tell
from afterimage_video.errors import InputError
from afterimage_video.program import PROG

DEFAULT_OUT = Path("studio")
LOOPBACK = "127.0.0.1"


def _port(text: str) -> int:
    if not text.isascii() or not text.isdigit() or len(text) > 5 or int(text) > 65535:
        message = f"{text!r}: give a port number, 0..65535 (0: a free one)"
        raise argparse.ArgumentTypeError(message)
    return int(text)


def add_studio(studio: argparse.ArgumentParser) -> None:
    studio.description = (
        "Serve the studio on 127.0.0.1 and open it in the browser. Exports and"
        " uploads go into --out. Ctrl-C ends it."
    )
    add = studio.add_argument
    add("preset", nargs="?", metavar="PRESET|FILE.toml", help="a preset to open (default: hello)")
    add(
        "--out",
        type=Path,
        default=DEFAULT_OUT,
        metavar="DIR",
        help="folder for exports and uploads (default: ./studio)",
    )
    add("--port", type=_port, default=0, metavar="N", help="port to serve on (default: a free one)")
    add(
        "--host",
        default=LOOPBACK,
        metavar="ADDRESS",
        help="address to serve on (default 127.0.0.1, this machine only)",
    )
    add("--no-browser", action="store_true", help="do not open the browser")
    add(
        "--allow-outside-paths",
        action="store_true",
        help="let the preset name files outside its own folder (trust the preset)",
    )


def run_studio(args: argparse.Namespace) -> int:
    """Serve until Ctrl-C; then one line, and status 0."""
    from afterimage_video.api.outputs import check_output_folder
    from afterimage_video.studio.opening import STARTING, settings_of_file
    from afterimage_video.studio.serve import bound_socket, guard_for, serve
    from afterimage_video.studio.server import StudioConfig
    from afterimage_video.studio.workspace import Workspace

    check_output_folder(args.out)
    space = Workspace(args.out)
    settings = (
        STARTING
        if args.preset is None
        else settings_of_file(args.preset, space, args.allow_outside_paths)
    )
    if args.host != LOOPBACK:
        tell(
            f"{PROG}: warning: --host {args.host}: the studio can be reached from other"
            " machines there; only the token keeps them out, and the connection is not encrypted"
        )
    try:
        sock = bound_socket(args.host, args.port)
    except OSError as error:
        message = f"--host {args.host} --port {args.port}: cannot serve there: {error.strerror}"
        raise InputError(message) from None
    config = StudioConfig(args.out, settings, guard_for(args.host, sock.getsockname()[1]))
    # Ctrl-C stops the server (uvicorn lets the requests under way finish, serve() the
    # exports), then reaches here: the studio's normal end.
    with contextlib.suppress(KeyboardInterrupt):
        serve(config, sock, lambda line: tell(f"{PROG}: {line}"), not args.no_browser)
    tell(f"{PROG}: studio stopped")
    return 0
