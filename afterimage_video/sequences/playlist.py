"""Playlists: several sequences, each with its plays, rests and card, rendered into one file.

A playlist is a TOML file::

    title = "exhibition, room 2"
    rest_seconds = 10            # default for every item
    [[items]]
    preset = "experiment-light-f3"   # a packaged preset's name or a file
    plays = 2
    [[items]]
    preset = "my-logo.toml"
    card = "Look at the centre of the cross"

Top-level keys (`rest_seconds`, `rest_level`, `card`, `card_seconds`) are the
defaults of every item; an item can set its own, and `plays`. All items must
share one image size (and, for a glTF scene, one visual angle); the file's frame
rate is the playlist's `fps`, or the first item's. Each item is rendered as its
preset says, its images named ``item-N/bias`` and so on, and the items' timelines
are laid end to end, so the distinct images of all items are coded once each,
whatever the plays. The manifest lists every item with its ``first_frame`` and ``frame_count``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.limits import MAX_TOTAL_SECONDS, total_text
from afterimage_video.output.export.atomic import Writer
from afterimage_video.output.export.clash import Input, refuse_clashes
from afterimage_video.output.export.delivery import Delivered, any_format_sequence
from afterimage_video.output.export.export import (
    cell_centre_mask,
    crosshair_mask,
    output_format,
    output_manifest,
    written_outputs,
)
from afterimage_video.output.export.formats import SCENE_FORMATS
from afterimage_video.output.export.request import VideoRequest
from afterimage_video.output.pictures.exhibition import (
    DEFAULT_CARD_SECONDS,
    Exhibition,
    check_card_text,
)
from afterimage_video.output.timing.framerate import fps_number, fps_rational, toml_fps
from afterimage_video.output.timing.shown import item_name, sequence_images
from afterimage_video.output.timing.timeline import Segment, Timeline, Timing, plan, played
from afterimage_video.output.writers.manifest import json_writer
from afterimage_video.output.writers.pngseq import write_staged
from afterimage_video.program import package_version
from afterimage_video.rendering.pipeline import RenderSettings, render
from afterimage_video.rendering.viewing import PAPER_DISTANCE_CM, PAPER_DPI, Viewing
from afterimage_video.sequences.catalogue import find_preset
from afterimage_video.sequences.options import (
    display_notes,
    displayed_options,
    render_settings,
    video_request,
)
from afterimage_video.sequences.presets import load_preset, preset_inputs
from afterimage_video.sourcefile import read_toml, stands_at

TOP_KEYS = {"title", "fps", "rest_seconds", "rest_level", "card", "card_seconds", "items"}
ITEM_KEYS = {"preset", "plays", "rest_seconds", "rest_level", "card", "card_seconds"}
MAX_ITEMS = 100
VIDEO_FORMATS = ("mp4", "mov", "mkv", "png-sequence")


def _fail(path: Path, where: str, what: str) -> InputError:
    return InputError(f"{path}: {where}: {what}")


@dataclass(frozen=True)
class Item:
    preset: Path
    plays: int
    rest_seconds: Fraction | None
    rest_level: float | None
    card: str | None
    card_seconds: Fraction | None


@dataclass(frozen=True)
class Playlist:
    path: Path
    title: str
    fps: Fraction | None
    items: tuple[Item, ...]


def _seconds(value: Any, path: Path, where: str) -> Fraction | None:
    from afterimage_video.limits import number_seconds

    if value is None:
        return None
    seconds = number_seconds(value)
    if isinstance(seconds, str):
        raise _fail(path, where, f"{value!r} {seconds}")
    return seconds


def _level(value: Any, path: Path, where: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value <= 1:
        raise _fail(path, where, f"{value!r} is not a grey level 0..1 (0 black, 1 white)")
    return float(value)


def _card(value: Any, path: Path, where: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise _fail(path, where, "give the card's text, or a .png file beside the playlist")
    if value.lower().endswith(".png"):
        return str(path.parent / value)
    try:
        check_card_text(value, "card")
    except InputError as error:
        raise _fail(path, where, str(error).removeprefix("card: ")) from None
    return value


def _item(entry: Any, index: int, defaults: dict[str, Any], path: Path) -> Item:
    where = f"items[{index}]"
    if not isinstance(entry, dict):
        raise _fail(path, where, "an item is a table: [[items]] with preset = NAME")
    unknown = sorted(set(entry) - ITEM_KEYS)
    if unknown:
        keys = ", ".join(sorted(ITEM_KEYS))
        raise _fail(path, f"{where}: key {unknown[0]!r}", f"unknown key; an item has {keys}")
    name = entry.get("preset")
    if not isinstance(name, str) or not name:
        raise _fail(path, f"{where}: key 'preset'", "give a packaged preset's name or a file")
    beside = path.parent / name
    try:
        preset = find_preset(str(beside) if stands_at(beside) else name)
    except InputError as error:
        raise _fail(path, f"{where}: key 'preset'", str(error)) from None
    plays = entry.get("plays", 1)
    if isinstance(plays, bool) or not isinstance(plays, int) or not 1 <= plays <= 10000:
        raise _fail(path, f"{where}: key 'plays'", f"{plays!r} is not a whole number 1..10000")
    merged = {**defaults, **entry}

    def key(name: str) -> str:
        return f"{where}: key {name!r}" if name in entry else f"key {name!r}"

    card = _card(merged.get("card"), path, key("card"))
    card_seconds = _seconds(merged.get("card_seconds"), path, key("card_seconds"))
    if card is not None and card_seconds is None:
        card_seconds = DEFAULT_CARD_SECONDS
    return Item(
        preset,
        plays,
        _seconds(merged.get("rest_seconds"), path, key("rest_seconds")),
        _level(merged.get("rest_level"), path, key("rest_level")),
        card,
        card_seconds,
    )


def load_playlist(path: Path) -> Playlist:
    document = read_toml(path, "playlist", InputError)
    unknown = sorted(set(document) - TOP_KEYS)
    if unknown:
        keys = ", ".join(sorted(TOP_KEYS))
        raise _fail(path, f"key {unknown[0]!r}", f"unknown key; a playlist has {keys}")
    title = document.get("title", path.stem)
    if not isinstance(title, str):
        raise _fail(path, "key 'title'", "give a title as a string")
    items = document.get("items")
    if not isinstance(items, list) or not items:
        raise _fail(path, "key 'items'", "give at least one [[items]] table with a preset")
    if len(items) > MAX_ITEMS:
        raise _fail(path, "key 'items'", f"{len(items)} items; a playlist has {MAX_ITEMS} at most")
    fps = None
    if "fps" in document:
        rate = toml_fps(document["fps"])
        if isinstance(rate, str):
            raise _fail(path, "key 'fps'", rate)
        fps = rate
    defaults = {k: document[k] for k in ITEM_KEYS & set(document)}
    loaded = tuple(_item(entry, k, defaults, path) for k, entry in enumerate(items, 1))
    return Playlist(path, " ".join(title.split()), fps, loaded)


@dataclass(frozen=True)
class _Rendered:
    images: dict[str, RGB]
    segments: list[Segment]
    probes: Any


@dataclass(frozen=True)
class ItemSequence:
    """One item rendered: its images (rest and card included, named item-N/bias ...),
    its timing and what else its writers need; for the video and the browser player."""

    images: dict[str, RGB]
    timing: Timing
    triggers: int
    settings: RenderSettings
    request: VideoRequest


def item_sequence(item: Item, index: int, fps: Fraction | None) -> ItemSequence:
    options = displayed_options(load_preset(item.preset).options)  # as render shows it
    request = replace(video_request(options, None, None), viewing=options.viewing)
    timing = replace(
        request.timing,
        fps=fps or request.timing.fps,
        plays=item.plays,
        rest_seconds=item.rest_seconds,
        card_seconds=item.card_seconds,
    )
    settings = render_settings(options)
    rendered = render(settings)
    triggers = len(rendered.trigger_images)
    play, _ = played(timing, triggers)
    exhibition = Exhibition(rest_level=item.rest_level, card=item.card)
    images = sequence_images(rendered, tuple(name for name, _ in play), exhibition)
    named = {item_name(index, name): image for name, image in images.items()}
    return ItemSequence(named, timing, triggers, settings, request)


def _render_item(
    item: Item, index: int, fps: Fraction | None, playlist: Path
) -> tuple[_Rendered, Fraction, VideoRequest]:
    sequence = item_sequence(item, index, fps)
    planned = plan(sequence.timing, sequence.triggers)
    geometry, crosshair = sequence.settings.geometry, sequence.settings.crosshair
    probes = cell_centre_mask(geometry) & ~crosshair_mask(geometry, crosshair)
    segments = [replace(s, image=item_name(index, s.image)) for s in planned.timeline.segments]
    return _Rendered(sequence.images, segments, probes), sequence.timing.fps, sequence.request


def playlist_inputs(playlist: Playlist) -> list[Input]:
    """Every file a render of the playlist reads: the playlist, each item's preset with the
    files it names, and the cards' pictures."""
    inputs: list[Input] = [("the playlist", playlist.path)]
    for index, item in enumerate(playlist.items, 1):
        inputs += preset_inputs(load_preset(item.preset))
        if item.card is not None and item.card.lower().endswith(".png"):
            inputs.append((f"the card of items[{index}]", Path(item.card)))
    return inputs


def render_playlist(
    playlist: Playlist, output: Path, profile: str | None, xr_distance: Fraction | None = None
) -> tuple[str, ...]:
    """Render every item and write them as one file (and its manifest); all or nothing. A
    glTF scene's quads are `xr_distance` metres away (None: 1 m)."""
    from afterimage_video.output.scene.writer import check_distance_use

    fmt = output_format(output)
    if fmt not in VIDEO_FORMATS + SCENE_FORMATS:
        message = (
            f"{output}: a playlist is written as .mp4, .mov, .mkv, a PNG sequence or a glTF"
            " scene (.glb, .gltf)"
        )
        raise InputError(message)
    check_distance_use(fmt, xr_distance)
    # Before any work: the items' one visual angle, which the scene's quads keep.
    viewing = playlist_viewing(playlist) if fmt in SCENE_FORMATS else None
    refuse_clashes(written_outputs(VideoRequest(output=output), 0, fmt), playlist_inputs(playlist))
    images: dict[str, RGB] = {}
    segments: list[Segment] = []
    entries: list[dict[str, Any]] = []
    size: tuple[int, int] | None = None
    fps = playlist.fps
    probes: Any = None
    first_request: VideoRequest | None = None
    for index, item in enumerate(playlist.items, 1):
        done, fps, request = _render_item(item, index, fps, playlist.path)
        first_request = first_request or request
        item_size = next(iter(done.images.values())).shape[1::-1]
        if size is None:
            size = item_size
        elif item_size != size:
            message = (
                f"{playlist.path}: items[{index}]: {item.preset.name} is"
                f" {item_size[0]}x{item_size[1]} px, the first item {size[0]}x{size[1]};"
                " one file has one size: give presets of the same size"
            )
            raise InputError(message)
        start = segments[-1].first_frame + segments[-1].frame_count if segments else 0
        shifted = [replace(s, first_frame=s.first_frame + start) for s in done.segments]
        frames = sum(s.frame_count for s in shifted)
        entries.append(
            {"preset": str(item.preset), "plays": item.plays, "first_frame": start}
            | {"frame_count": frames}
            | dict(request.extra)  # its viewing and display, as render's manifest has them
        )
        segments += shifted
        images |= done.images
        probes = done.probes if probes is None else probes | done.probes
    assert fps is not None and first_request is not None  # one item at least
    timeline = Timeline(fps, tuple(segments))
    if timeline.seconds > MAX_TOTAL_SECONDS:
        message = (
            f"{playlist.path}: the playlist lasts {total_text(timeline.seconds)}; 24 h at most"
        )
        raise InputError(message)
    request = replace(first_request, output=output, profile=profile)
    if fmt in SCENE_FORMATS:
        from afterimage_video.output.scene.writer import scene_sequence

        scene = scene_sequence(fmt, images, timeline, viewing, xr_distance)
        delivered = Delivered(scene.writer, scene.notes, scene.manifest)
    else:
        delivered = any_format_sequence(output, fmt, images, timeline, request, probes)
    document = _manifest(playlist, timeline, entries, fmt, delivered.manifest)
    outputs: dict[Path, Writer] = {output_manifest(output): json_writer(document)}
    if delivered.writer is not None:
        outputs[output] = delivered.writer
    write_staged(outputs, delivered.staged)
    return playlist_notes(playlist) + tuple(delivered.notes)


def _manifest(
    playlist: Playlist,
    timeline: Timeline,
    items: list[dict[str, Any]],
    fmt: str,
    keys: dict[str, Any],
) -> dict[str, Any]:
    return {
        "version": package_version(),
        "title": playlist.title,
        "playlist": str(playlist.path),
        "format": fmt,
        **keys,
        "fps": fps_number(timeline.fps),
        "fps_rational": fps_rational(timeline.fps),
        "frame_count": timeline.frame_count,
        "seconds": float(timeline.seconds),
        "items": items,
        "segments": [
            {
                "image": s.image,
                "kind": s.kind,
                "first_frame": s.first_frame,
                "frame_count": s.frame_count,
            }
            for s in timeline.segments
        ],
    }


def playlist_notes(playlist: Playlist) -> tuple[str, ...]:
    """What render says of each item's display and viewing, the items named: one line for
    each different note, with every item it is about."""
    about: dict[str, list[str]] = {}
    for index, item in enumerate(playlist.items, 1):
        options = displayed_options(load_preset(item.preset).options)
        for note in display_notes(options):
            about.setdefault(note, []).append(f"items[{index}] ({item.preset.name})")
    return tuple(f"{', '.join(items)}: {note}" for note, items in about.items())


def playlist_viewing(playlist: Playlist) -> Viewing | None:
    """The viewing every item is made for, for what shows them all at one visual angle (the
    xr page, a glTF scene): each preset's viewing, or its display's; None (the paper's)
    where none gives one. Items whose pixels would be seen at different angles are refused."""
    viewings = [
        displayed_options(load_preset(item.preset).options).viewing for item in playlist.items
    ]
    first = viewings[0]
    for index, (item, viewing) in enumerate(zip(playlist.items, viewings, strict=True), 1):
        if _pixel_angle(viewing) != _pixel_angle(first):
            message = (
                f"{playlist.path}: items[{index}]: {item.preset.name} is made to be seen at"
                f" {_viewing_text(viewing)}, the first item at {_viewing_text(first)}; shown"
                " together, they need one visual angle: give presets of the same viewing"
            )
            raise InputError(message)
    return first


def _pixel_angle(viewing: Viewing | None) -> Fraction:
    """What a pixel's visual angle goes by: dots per inch times distance (98@60 = 196@30)."""
    if viewing is None:
        return Fraction(PAPER_DPI) * Fraction(PAPER_DISTANCE_CM)
    return viewing.dpi * viewing.distance_cm


def _viewing_text(viewing: Viewing | None) -> str:
    return "the paper's 98@60" if viewing is None else viewing.text
