"""The options of `render` for film and exhibition delivery: profile, timecode, loops.

Kept apart from :mod:`afterimage_video.cli.main` so that the formats' options
read together: which codec (``--profile``, by container), the start timecode
of a .mov or .mp4, and an exhibition loop's rests, cards and duration.
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from afterimage_video.output.export.request import VideoRequest

PROFILE_HELP = (
    "the codec within the container. .mp4: browser (default; H.264 High, yuv420p, plays in"
    " browsers and QuickTime, greys within 2/255), exact (lossless RGB H.264, pixels equal to"
    " the stills; not for browsers or QuickTime), hevc (H.265 for 4K players, tagged hvc1),"
    " browser-444 (H.264 High 4:4:4, yuv444p: colour renders with small squares; plays in"
    " Chromium, not in Safari or QuickTime)."
    " .mov: prores (default; ProRes 422 HQ, 10-bit), prores-4444, dnxhr (DNxHR HQX)."
    " .mkv: archive (FFV1 version 3, RGB, lossless)"
)


def add_delivery_options(add: Any) -> None:
    from afterimage_video.output.export.formats import ALL_PROFILES

    add("--profile", choices=ALL_PROFILES, help=PROFILE_HELP)
    add(
        "--timecode",
        metavar="HH:MM:SS:FF",
        help="start timecode of a .mov or .mp4 (a timecode track); HH:MM:SS;FF is drop-frame,"
        " at 29.97 fps and its multiples only",
    )


def check_timecode_format(args: argparse.Namespace, fmt: str | None) -> None:
    from afterimage_video.errors import InputError
    from afterimage_video.output.export.formats import TIMECODE_FORMATS

    if args.timecode is not None and fmt not in TIMECODE_FORMATS:
        where = "no video" if fmt is None else f"a {fmt} file"
        message = f"--timecode: only .mov and .mp4 carry a timecode track; this writes {where}"
        raise InputError(message)


def add_exhibition_options(add: Any) -> None:
    add(
        "--rest-seconds",
        metavar="S",
        help="a rest after every play (the last included): uniform grey with the crosshair",
    )
    add(
        "--rest-level",
        type=float,
        metavar="L",
        help="the rest's grey, 0..1 (default: the mean grey of the last trigger image, so that"
        " no new afterimage forms)",
    )
    add(
        "--card",
        metavar="TEXT|FILE.png",
        help="a title or instruction card before every play (default text: the paper's"
        " viewing instruction, when --card-seconds is given)",
    )
    add("--card-seconds", metavar="S", help="how long the card shows (default 5 s)")
    add(
        "--duration",
        metavar="T",
        help="instead of --loop: whole plays until T is reached (e.g. 1h, 90min, 600s)",
    )


def with_delivery(request: VideoRequest, args: argparse.Namespace) -> VideoRequest:
    """The request with the command line's timecode, rests, card and duration."""
    from afterimage_video.errors import InputError
    from afterimage_video.output.pictures.exhibition import (
        DEFAULT_CARD_SECONDS,
        Exhibition,
        check_card_text,
        check_rest_level,
        parse_duration,
    )
    from afterimage_video.output.timing.timeline import parse_seconds

    if args.duration is not None and args.loop is not None:
        message = "--duration and --loop both set the plays: give one"
        raise InputError(message)
    card_seconds = None
    if args.card_seconds is not None:
        card_seconds = parse_seconds(args.card_seconds, "--card-seconds")
    elif args.card is not None:
        card_seconds = DEFAULT_CARD_SECONDS
    rest = None if args.rest_seconds is None else parse_seconds(args.rest_seconds, "--rest-seconds")
    timing = replace(
        request.timing,
        rest_seconds=rest,
        card_seconds=card_seconds,
        duration=None if args.duration is None else parse_duration(args.duration),
    )
    level = None if args.rest_level is None else check_rest_level(args.rest_level)
    check_card_text(args.card)  # here, before any work: a text no font draws is refused
    exhibition = Exhibition(rest_level=level, card=args.card)
    return replace(request, timing=timing, exhibition=exhibition, timecode=args.timecode)
