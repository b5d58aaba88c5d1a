"""The player page: a rendered sequence as one self-contained HTML file.

The page gets the still images themselves (PNG, exact greys) and every
segment's duration in seconds; it measures the display's refresh and counts
the durations in display frames itself (``engine.js``), so the same file times
correctly on a 60 Hz laptop and a 120 Hz monitor.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.output.pictures.exhibition import Exhibition
from afterimage_video.output.timing.shown import item_name, sequence_images, trigger_name
from afterimage_video.output.timing.timeline import Timing, played
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.sequences.playlist import Playlist, item_sequence
from afterimage_video.web.page import page_html, png_data_uri, surround_hex


@dataclass(frozen=True)
class Shown:
    """One image on screen for `seconds`: a name of the page's images."""

    image: str
    seconds: Fraction


def sequence_segments(timing: Timing, triggers: int) -> tuple[Shown, ...]:
    """The images of one sequence in the order shown, every play of it, cards and rests
    included, as the video timeline lays them out (the paper's durations where none are
    given)."""
    play, plays = played(timing, triggers)
    return tuple(Shown(image, seconds) for image, seconds in play) * plays


def segments_data(segments: Sequence[Shown]) -> list[dict[str, Any]]:
    return [{"image": s.image, "seconds": float(s.seconds)} for s in segments]


def player_data(
    title: str, images: Mapping[str, RGB], segments: Sequence[Shown], surround: str
) -> dict[str, Any]:
    """What the player page reads: its images (only those shown) and their segments."""
    shown = dict.fromkeys(segment.image for segment in segments)
    first = next(iter(images.values()))
    return {
        "title": title,
        "width": int(first.shape[1]),
        "height": int(first.shape[0]),
        "surround": surround,
        "images": {name: png_data_uri(images[name]) for name in shown},
        "segments": segments_data(segments),
    }


def player_html(
    rendered: Rendered, timing: Timing, title: str, exhibition: Exhibition | None = None
) -> str:
    """The page for one rendered sequence (with its card and rest, if any); the surround
    is the last trigger's mean grey, which leaves no new afterimage when the trigger
    gives way to it."""
    segments = sequence_segments(timing, len(rendered.trigger_images))
    shown = tuple(segment.image for segment in segments)
    images = sequence_images(rendered, shown, exhibition or Exhibition())
    surround = surround_hex(rendered.settings.colour is not None, rendered.trigger_images[-1])
    return page_html("player.html", player_data(title, images, segments, surround))


def playlist_html(playlist: Playlist) -> str:
    """The page for a playlist: every item's sequence with its plays, card and rest, one
    after another, as the playlist's video has them; one image size for all."""
    return page_html("player.html", playlist_data(playlist))


def playlist_data(playlist: Playlist) -> dict[str, Any]:
    """What the page of a playlist reads (player_data): every item's images, named
    item-N/..., and segments in turn."""
    images: dict[str, RGB] = {}
    segments: list[Shown] = []
    last_triggers = []
    in_colour = False
    size = None
    for index, item in enumerate(playlist.items, 1):
        sequence = item_sequence(item, index, playlist.fps)
        shown = sequence_segments(sequence.timing, sequence.triggers)
        segments += [Shown(item_name(index, s.image), s.seconds) for s in shown]
        last = sequence.images[item_name(index, trigger_name(sequence.triggers))]
        if size is not None and last.shape != size:
            message = (
                f"{playlist.path}: items[{index}]: {item.preset.name} is"
                f" {last.shape[1]}x{last.shape[0]} px, the first item {size[1]}x{size[0]};"
                " one page shows one size: give presets of the same size"
            )
            raise InputError(message)
        size = last.shape
        last_triggers.append(last)
        in_colour = in_colour or sequence.settings.colour is not None
        images |= sequence.images
    surround = surround_hex(in_colour, *last_triggers)
    return player_data(playlist.title, images, segments, surround)
