"""Everything the API and the studio take from the output stage, in one place: the writers
``render`` uses (video, glTF scene, stills, sheet, player and xr pages, preset), the
timeline, PNG bytes.

Each output is written as ``render`` writes it, through
:func:`afterimage_video.output.export.export.export` or
:func:`afterimage_video.output.export.atomic.write_all` (all or nothing, an existing file left
as it was by a failed run).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from dataclasses import replace
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.output.export.atomic import check_output_folder, write_all
from afterimage_video.output.export.export import export
from afterimage_video.output.export.request import VideoRequest
from afterimage_video.output.scene.geometry import DEFAULT_DISTANCE_M, DISTANCE_FLAG, parse_distance
from afterimage_video.output.scene.writer import check_distance_use
from afterimage_video.output.timing.timeline import Timeline, Timing, plan
from afterimage_video.output.writers.previews import timeline_seconds
from afterimage_video.output.writers.stills import png_bytes
from afterimage_video.perception.previews import Seconds
from afterimage_video.rendering.pipeline import Rendered, RenderSettings
from afterimage_video.sequences.options import SequenceOptions, video_request

Progress = Callable[[str], None]

__all__ = [
    "Progress",
    "check_distance_use",
    "check_output_folder",
    "contact_sheet_image",
    "player_page",
    "png_bytes",
    "request_for",
    "sequence_seconds",
    "sequence_timeline",
    "write_bytes",
    "write_player",
    "write_sequence",
    "write_text",
    "write_xr",
    "xr_distance_of",
    "xr_page",
]


def request_for(options: SequenceOptions, output: Path | None, stills: Path | None) -> VideoRequest:
    """The request `render` makes for these options: their timing, quality and viewing."""
    return replace(video_request(options, output, stills), viewing=options.viewing)


def sequence_timeline(options: SequenceOptions, triggers: int) -> Timeline:
    """The frames the video of these options has, as render plans them."""
    return plan(request_for(options, None, None).timing, triggers).timeline


def sequence_seconds(options: SequenceOptions, triggers: int) -> Seconds:
    """The bias's and each trigger's seconds, at which the afterimage is predicted."""
    return timeline_seconds(sequence_timeline(options, triggers))


def write_sequence(
    settings: RenderSettings,
    options: SequenceOptions,
    output: Path | None = None,
    stills: Path | None = None,
    progress: Progress | None = None,
    xr_distance: Fraction | None = None,
) -> tuple[str, ...]:
    """The video or glTF scene (its format from the suffix) with its manifest, and/or the
    stills, exactly as `render PRESET -o OUTPUT --stills STILLS [--xr-distance D]` writes
    them; returns the notes."""
    request = request_for(options, output, stills)
    request = replace(request, progress=progress, xr_distance=xr_distance)
    return export(settings, request)


def xr_distance_of(value: float | str) -> Fraction:
    """A distance in metres given in Python (2, 0.6, "2.5m") as --xr-distance reads its text:
    a float by its shortest decimal (0.6 is 3/5, as "0.6" is), within the same bounds and
    with the same messages."""
    if isinstance(value, str):
        return parse_distance(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        message = f"{DISTANCE_FLAG} {value!r}: give the distance in metres, e.g. 1 or 0.6"
        raise InputError(message)
    number = value if isinstance(value, int) else float(value)
    # 1e-05 written out as 0.00001: the bounds' message rather than the form's.
    return parse_distance(format(Decimal(repr(number)), "f"))


def _text_writer(text: str) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(text, encoding="utf-8")

    return write


def write_bytes(path: Path, data: bytes) -> None:
    """A file of bytes (an upload kept by the studio) written all or nothing."""

    def write(target: Path) -> None:
        target.write_bytes(data)

    write_all({path: write})


def write_text(path: Path, text: str) -> None:
    """A text file (a preset, a player page) written all or nothing."""
    write_all({path: _text_writer(text)})


def write_player(path: Path, rendered: Rendered, options: SequenceOptions, title: str) -> None:
    """The player page of `player PRESET -o PATH`."""
    write_text(path, player_page(rendered, options, title))


def _page_timing(options: SequenceOptions) -> Timing:
    """A page's timing: the video's, played `loop` times (once when not set)."""
    return replace(request_for(options, None, None).timing, plays=options.loop or 1)


def player_page(rendered: Rendered, options: SequenceOptions, title: str) -> str:
    from afterimage_video.web.player import player_html

    return player_html(rendered, _page_timing(options), title)


def xr_page(
    rendered: Rendered, options: SequenceOptions, title: str, distance: Fraction | None = None
) -> str:
    """The page of `xr PRESET -o PATH [--xr-distance D]`: the player's with a WebXR session,
    its quads `distance` metres away (None: 1 m) at the visual angle of the viewing."""
    from afterimage_video.output.pictures.exhibition import Exhibition
    from afterimage_video.web.xr import xr_html

    timing, viewing = _page_timing(options), options.viewing
    return xr_html(rendered, timing, title, Exhibition(), viewing, distance or DEFAULT_DISTANCE_M)


def write_xr(
    path: Path,
    rendered: Rendered,
    options: SequenceOptions,
    title: str,
    distance: Fraction | None = None,
) -> None:
    """The xr page of `xr PRESET -o PATH`, written all or nothing."""
    write_text(path, xr_page(rendered, options, title, distance))


def contact_sheet_image(rendered: Rendered, predicted: tuple[RGB, ...] = ()) -> RGB:
    """The contact sheet of `render --sheet`: bias, triggers, targets, predicted afterimages."""
    from afterimage_video.output.pictures.sheets import contact_sheet, sheet_content

    return contact_sheet(sheet_content(rendered, predicted))
