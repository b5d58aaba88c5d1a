"""`render ... -o scene.glb` takes --xr-distance: how far the scene's quads stand."""

from __future__ import annotations

import argparse
from fractions import Fraction
from typing import Any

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

