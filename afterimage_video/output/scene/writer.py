"""The scene for the export: `render ... -o scene.glb` (or .gltf) writes the same timeline
as the video would, its images as the stills' PNG bytes.

Also the checks of --xr-distance: it is the scene's (and the xr page's), so an output of
another format refuses it rather than ignore it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from afterimage_video.arrays import RGB
from afterimage_video.errors import InputError
from afterimage_video.output.export.formats import SCENE_FORMATS
from afterimage_video.output.scene.container import glb_bytes, gltf_bytes
from afterimage_video.output.scene.document import SceneParts, scene_document
from afterimage_video.output.scene.geometry import (
    DEFAULT_DISTANCE_M,
    DISTANCE_FLAG,
    quad_for,
    scene_entry,
)
from afterimage_video.output.scene.keys import animation_keys, rounding_note, segment_extras
from afterimage_video.output.timing.timeline import Timeline
from afterimage_video.output.writers.stills import png_bytes
from afterimage_video.program import PROG, package_version
from afterimage_video.rendering.viewing import Viewing


@dataclass(frozen=True)
class SceneSequence:
    """The scene's writer, the notes for the user and the keys it adds to the manifest."""

    writer: Callable[[Path], None]
    notes: tuple[str, ...]
    manifest: dict[str, Any]


def check_distance_use(fmt: str | None, distance: Fraction | None) -> None:
    """Refuse --xr-distance for an output that is no scene: it would be silently unused."""
    if distance is not None and fmt not in SCENE_FORMATS:
        what = "no output" if fmt is None else f"a .{fmt} file"
        message = (
            f"{DISTANCE_FLAG} is for a glTF scene (-o OUT.glb or OUT.gltf) and the xr page;"
            f" -o writes {what}"
        )
        raise InputError(message)


def scene_bytes(
    fmt: str,
    images: Mapping[str, RGB],
    timeline: Timeline,
    viewing: Viewing | None,
    distance: Fraction,
) -> tuple[bytes, dict[str, Any]]:
    """The .glb or .gltf of the timeline's images, and the scene's geometry entry."""
    shown = {name: images[name] for name in timeline.images}
    first = next(iter(shown.values()))
    size = (int(first.shape[1]), int(first.shape[0]))
    quad = quad_for(size, viewing, distance)
    keys = animation_keys(timeline)
    nodes = {name: k + 1 for k, name in enumerate(shown)}
    geometry = scene_entry(quad, viewing, size)
    extras = {**segment_extras(timeline, nodes), **geometry}
    parts = SceneParts(
        pngs={name: png_bytes(image) for name, image in shown.items()},
        quad=quad,
        keys=keys,
        extras=extras,
        generator=f"{PROG} {package_version()}",
    )
    document, buffer = scene_document(parts, embed=fmt == "gltf")
    data = gltf_bytes(document, buffer) if fmt == "gltf" else glb_bytes(document, buffer)
    return data, geometry


def scene_sequence(
    fmt: str,
    images: Mapping[str, RGB],
    timeline: Timeline,
    viewing: Viewing | None,
    distance: Fraction | None,
) -> SceneSequence:
    data, geometry = scene_bytes(fmt, images, timeline, viewing, distance or DEFAULT_DISTANCE_M)
    note = rounding_note(animation_keys(timeline), timeline.fps)

    def write(path: Path) -> None:
        path.write_bytes(data)

    return SceneSequence(write, () if note is None else (note,), {"scene": geometry})
