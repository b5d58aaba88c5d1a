"""The xr page: the player's page with a WebXR session added (xr.js, three.js inlined).

It carries what the player's does (the stills, every segment's seconds, the surround) and
where the quads stand in a headset: the distance and the size that keep the visual angle
of the viewing the sequence was made for, computed as the glTF scene computes them
(output/scene/geometry.py), so the page and a .glb of the same sequence agree. A playlist's
page holds its items in turn, as the player's does, at the one visual angle they share.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from afterimage_video.output.pictures.exhibition import Exhibition
from afterimage_video.output.scene.geometry import quad_for, scene_entry
from afterimage_video.output.timing.shown import sequence_images
from afterimage_video.output.timing.timeline import Timing
from afterimage_video.rendering.pipeline import Rendered
from afterimage_video.rendering.viewing import Viewing
from afterimage_video.sequences.playlist import Playlist, playlist_viewing
from afterimage_video.web.page import page_html, surround_hex
from afterimage_video.web.player import player_data, playlist_data, sequence_segments


def xr_geometry(
    size: tuple[int, int], viewing: Viewing | None, distance: Fraction
) -> dict[str, Any]:
    """The page's `xr`: the quad's distance and size in metres, its angles, the viewing."""
    quad = quad_for(size, viewing, distance)
    entry = scene_entry(quad, viewing, size)
    # The page draws the quad at these sizes: unrounded, as the scene's vertices are.
    return {**entry, "quad_m": [quad.width_m, quad.height_m]}


def xr_html(
    rendered: Rendered,
    timing: Timing,
    title: str,
    exhibition: Exhibition,
    viewing: Viewing | None,
    distance: Fraction,
) -> str:
    """The page for one rendered sequence, with its card and rest if any."""
    segments = sequence_segments(timing, len(rendered.trigger_images))
    shown = tuple(segment.image for segment in segments)
    images = sequence_images(rendered, shown, exhibition)
    surround = surround_hex(rendered.settings.colour is not None, rendered.trigger_images[-1])
    return _xr_page(player_data(title, images, segments, surround), viewing, distance)


def xr_playlist_html(playlist: Playlist, distance: Fraction) -> str:
    """The page for a playlist: its items in turn, as the player's page of it plays them, at
    the one visual angle they share."""
    return _xr_page(playlist_data(playlist), playlist_viewing(playlist), distance)


def _xr_page(data: dict[str, Any], viewing: Viewing | None, distance: Fraction) -> str:
    size = (data["width"], data["height"])
    return page_html("xr.html", {**data, "xr": xr_geometry(size, viewing, distance)})
