"""The JSON manifest written beside every output: what was made, and from what."""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from afterimage_video.output.timing.framerate import fps_number, fps_rational
from afterimage_video.output.timing.timeline import Timeline
from afterimage_video.program import package_version
from afterimage_video.rendering.pipeline import Rendered


def manifest(rendered: Rendered) -> dict[str, Any]:
    settings = rendered.settings
    geometry = settings.geometry
    if settings.colour is not None:
        from afterimage_video.output.writers.colourmanifest import colour_manifest

        return colour_manifest(rendered, settings.colour)
    return {
        "version": package_version(),
        "size": [geometry.width, geometry.height],
        "square": geometry.square,
        "grid": [geometry.columns, geometry.rows],
        "blur": settings.blur,
        "seed": settings.seed,
        "rules": {"name": settings.rules.name, "pairs": settings.rules.as_triples()},
        "targets": [grid.tolist() for grid in rendered.targets],
    }


def timeline_entries(timeline: Timeline) -> dict[str, Any]:
    """The timeline keys: frame rate, total frames, and where every segment starts."""
    return {
        "fps": fps_number(timeline.fps),
        "fps_rational": fps_rational(timeline.fps),
        "frame_count": timeline.frame_count,
        "seconds": float(timeline.seconds),
        "segments": [
            {
                "image": segment.image,
                "kind": segment.kind,
                "first_frame": segment.first_frame,
                "frame_count": segment.frame_count,
            }
            for segment in timeline.segments
        ],
    }


def sequence_manifest(
    rendered: Rendered, timeline: Timeline, extra: dict[str, Any] | None = None
) -> dict[str, Any]:
    """The manifest of a video: the images' keys, the timeline's, then any extra keys."""
    document = manifest(rendered)
    document.update(timeline_entries(timeline))
    document.update(extra or {})
    return document


def manifest_path(output: Path) -> Path:
    """OUT.mp4 -> OUT.json."""
    return output.with_suffix(".json")


_NUMBER_LIST = re.compile(r"\[([-0-9.eE,\s]*)\]")


def to_json(document: dict[str, Any]) -> str:
    """Indented JSON with every list of numbers on one line, so a grid reads row by row."""
    text = json.dumps(document, indent=2)
    return _NUMBER_LIST.sub(lambda match: "[" + " ".join(match.group(1).split()) + "]", text)


def json_writer(document: dict[str, Any]) -> Callable[[Path], None]:
    def write(path: Path) -> None:
        path.write_text(to_json(document) + "\n", encoding="utf-8")

    return write
